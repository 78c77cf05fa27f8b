#!/usr/bin/env bash
# Plots and the summary table of a run: report.sh RUN_DIR METHOD...
#   success.png       frozen-evaluation success on the held-out suite against rollouts collected,
#                     per method, with the SFT policy's level marked
#   groups_kept.png   fraction of groups that gave gradient (GRPO or hindsight term) per step
#   train_success.png success of the training rollouts (exploration noise on) per step
#   summary.md        final success, steps for LfH to reach GRPO's final success, the ratio
# Needs jq, gnuplot (install_deps.sh) and lfh-config (build/bin, or LFH_BIN).
set -euo pipefail
run_dir="$1"
shift
methods=("$@")
tmp="$run_dir/plots"
mkdir -p "$tmp"

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
bin="${LFH_BIN:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build/bin}"
suite=$(lfh_config_get "$run_dir/config.yaml" actor.suite)  # the held-out suite the run was evaluated on
sft_json="$run_dir/eval/sft_${suite:-heldout_task}.json"
sft_sr=$(jq '.result.success_rate' "$sft_json" 2>/dev/null || echo 0)

# Per method: eval.tsv (step rollouts success), steps.tsv (step rollouts train_success kept).
for m in "${methods[@]}"; do
  metrics="$run_dir/$m/metrics.jsonl"
  [ -s "$metrics" ] || continue
  jq -r '[.step, .rollouts, .train_success, .groups_kept] | @tsv' "$metrics" > "$tmp/$m.steps.tsv"
  {
    printf '0\t0\t%s\n' "$sft_sr"
    for f in "$run_dir"/eval/"${m}"_step_*.json; do
      [ -s "$f" ] || continue
      step=$(basename "$f" .json | sed 's/.*step_0*//')
      [ -n "$step" ] || step=0
      rollouts=$(jq -r --argjson s "$step" 'select(.step == $s) | .rollouts' "$metrics" | tail -1)
      printf '%s\t%s\t%s\n' "$step" "${rollouts:-0}" "$(jq '.result.success_rate' "$f")"
    done
  } | sort -n > "$tmp/$m.eval.tsv"
done

source "$(dirname "${BASH_SOURCE[0]}")/plot.sh"
lfh_plot "$run_dir/success.png" "Held-out success on $suite (frozen policy)" "rollouts collected" "success rate" eval.tsv "2:3" linespoints \
  "set arrow from graph 0, first $sft_sr to graph 1, first $sft_sr nohead dt 2 lw 2 lc rgb 'gray'; set label 'SFT policy' at graph 0.02, first $sft_sr offset 0,0.7"
lfh_plot "$run_dir/groups_kept.png" "Groups that give gradient" "learner step" "fraction of groups kept" steps.tsv "1:4" linespoints
lfh_plot "$run_dir/train_success.png" "Training rollouts (with exploration noise)" "learner step" "success rate" steps.tsv "1:3" linespoints

# Summary: final success = mean of the last 3 evaluations; steps to reach GRPO's final success.
final() { tail -n 3 "$tmp/$1.eval.tsv" | awk '{s += $3; n++} END {if (n) printf "%.3f", s / n; else print "nan"}'; }
first_reach() { awk -v t="$2" '$3 + 1e-9 >= t && $1 > 0 {print $1; exit}' "$tmp/$1.eval.tsv"; }
kept() { awk '{s += $4; n++} END {if (n) printf "%.2f", s / n; else print "nan"}' "$tmp/$1.steps.tsv"; }
{
  echo "# Run $(basename "$run_dir")"
  echo
  echo "SFT policy on the held-out suite ($suite): $sft_sr (train suite: $(jq '.result.success_rate' "$run_dir/eval/sft_train.json" 2>/dev/null || echo '?'))"
  echo
  echo "| method | steps | final success (mean of last 3 evals) | mean groups kept |"
  echo "|---|---|---|---|"
  for m in "${methods[@]}"; do
    [ -s "$tmp/$m.steps.tsv" ] || continue
    echo "| $m | $(wc -l < "$tmp/$m.steps.tsv") | $(final "$m") | $(kept "$m") |"
  done
  if [ -s "$tmp/grpo.eval.tsv" ] && [ -s "$tmp/lfh.eval.tsv" ]; then
    s=$(final grpo)
    tg=$(first_reach grpo "$s")
    tl=$(first_reach lfh "$s")
    echo
    if awk -v s="$s" 'BEGIN {exit !(s <= 0)}'; then
      echo "GRPO's final success is 0: the sample-efficiency ratio is undefined for this run."
    else
      echo "GRPO's final success $s: GRPO first reaches it at step ${tg:-never}, LfH at step ${tl:-never}."
    fi
    if [ -n "${tg:-}" ] && [ -n "${tl:-}" ] && awk -v s="$s" 'BEGIN {exit !(s > 0)}'; then
      echo "Sample-efficiency ratio t_G / t_L = $(awk -v a="$tg" -v b="$tl" 'BEGIN {printf "%.2f", a / b}') (one seed)."
    fi
  fi
  echo
  {
    if [ -s "$sft_json" ]; then printf 'sft\t%s\n' "$sft_json"; fi
    for m in "${methods[@]}"; do lfh_latest_eval "$m" "$run_dir"/eval/"${m}"_step_*.json; done
  } | lfh_task_table "on $suite (SFT, and each method's last evaluation)"
  echo
  echo "Plots: success.png, groups_kept.png, train_success.png. Videos: videos/."
} > "$run_dir/summary.md"
cat "$run_dir/summary.md"
