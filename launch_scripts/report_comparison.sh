#!/usr/bin/env bash
# Plots and the table of run_comparison.sh for one suite:
#   report_comparison.sh RUN_DIR SUITE METHOD...
# Reads RUN_DIR/SUITE/METHOD/seedK/{metrics.jsonl,eval/step_*.json} and the initial policy's
# evaluation (RUN_DIR/SUITE/eval/init*.json); writes into RUN_DIR/SUITE/:
#   success.png      frozen-policy success against rollouts: mean over seeds, min-max bars,
#                    the initial policy's level marked
#   groups_kept.png  mean fraction of groups with gradient per learner step
#   summary.md       per method: seeds, final success (per seed the mean of its last two
#                    evaluations; mean ± sd over seeds), groups kept, the step at which the mean
#                    curve first reaches its GRPO reference's final success, the
#                    sample-efficiency ratio, and the mean over all evaluations (area under the
#                    curve: robust where curves are not monotone), how many of its hindsight
#                    relabels name a goal of the suite (what hindsight can teach that the
#                    evaluation sees), and the hindsight ratio r~'s quantiles (how much of the
#                    hindsight term the clip leaves)
#   with lfh-compare built (LFH_BIN, else build/bin): its statistics section in summary.md
#   (final success ± SE, pooled Wilson intervals, per-seed paired differences against grpo, the
#   ratio's paired bootstrap, what transfers) and success_se.png (mean ± SE over seeds per step)
# A method's GRPO reference is GRPO with the same dual clip and noise options when that is in
# the report (lfh-dual3-std0.5 against grpo-dual3-std0.5: like for like), else plain grpo.
# Needs jq, awk and gnuplot (install_deps.sh).
set -euo pipefail
run_dir="$1"
suite="$2"
shift 2
methods=("$@")
sdir="$run_dir/$suite"
tmp="$sdir/plots"
mkdir -p "$tmp"
# Two launchers finishing together report on the same folder: one at a time (plots/ is shared).
exec {report_lock}>>"$sdir/.report.lock"
flock "$report_lock"

# Success of the initial policy: one file (SFT) or one per seed (scratch).
init_sr() {  # init_sr SEED
  local f="$sdir/eval/init.json"
  [ -s "$f" ] || f="$sdir/eval/init_seed$1.json"
  jq '.result.success_rate' "$f" 2>/dev/null || echo nan
}
init_mean=$(for f in "$sdir"/eval/init*.json; do [ -s "$f" ] && jq '.result.success_rate' "$f"; done |
  awk '{s += $1; n++} END {if (n) printf "%.3f", s / n; else print 0}')

# Per method: raw.tsv (seed step rollouts success), eval.tsv (step rollouts mean min max n),
# kept.tsv (step mean-kept n).
for m in "${methods[@]}"; do
  : > "$tmp/$m.raw.tsv"
  : > "$tmp/$m.keptraw.tsv"
  for sd in "$sdir/$m"/seed*; do
    [ -s "$sd/metrics.jsonl" ] || continue
    seed="${sd##*/seed}"
    printf '%s\t0\t0\t%s\n' "$seed" "$(init_sr "$seed")" >> "$tmp/$m.raw.tsv"
    for f in "$sd"/eval/step_*.json; do
      [ -s "$f" ] || continue
      step=$(basename "$f" .json | sed 's/^step_0*//')
      [ -n "$step" ] || step=0
      rollouts=$(jq -r --argjson s "$step" 'select(.step == $s) | .rollouts' "$sd/metrics.jsonl" | tail -1)
      printf '%s\t%s\t%s\t%s\n' "$seed" "$step" "${rollouts:-0}" "$(jq '.result.success_rate' "$f")" >> "$tmp/$m.raw.tsv"
    done
    jq -r '[.step, .groups_kept] | @tsv' "$sd/metrics.jsonl" | sed "s/^/$seed\t/" >> "$tmp/$m.keptraw.tsv"
  done
  sort -k2,2n "$tmp/$m.raw.tsv" | awk -F'\t' '
    { k = $2; if (!(k in n)) { order[++c] = k; lo[k] = $4; hi[k] = $4 }
      n[k]++; s[k] += $4; r[k] += $3; if ($4 < lo[k]) lo[k] = $4; if ($4 > hi[k]) hi[k] = $4 }
    END { for (i = 1; i <= c; i++) { k = order[i]; printf "%s\t%.0f\t%.4f\t%.4f\t%.4f\t%d\n", k, r[k] / n[k], s[k] / n[k], lo[k], hi[k], n[k] } }' \
    > "$tmp/$m.eval.tsv"
  sort -k2,2n "$tmp/$m.keptraw.tsv" | awk -F'\t' '
    { k = $2; if (!(k in n)) order[++c] = k; n[k]++; s[k] += $3 }
    END { for (i = 1; i <= c; i++) { k = order[i]; printf "%s\t%.4f\t%d\n", k, s[k] / n[k], n[k] } }' > "$tmp/$m.kept.tsv"
done

source "$(dirname "${BASH_SOURCE[0]}")/plot.sh"
compare="${LFH_BIN:-$(dirname "${BASH_SOURCE[0]}")/../build/bin}/lfh-compare"
lfh_plot "$sdir/success.png" "$suite: frozen-policy success (mean over seeds, min-max bars)" "rollouts collected" \
  "success rate" eval.tsv "2:3:4:5" yerrorlines \
  "set arrow from graph 0, first $init_mean to graph 1, first $init_mean nohead dt 2 lw 2 lc rgb 'gray'; set label 'initial policy' at graph 0.02, first $init_mean offset 0,0.7"
lfh_plot "$sdir/groups_kept.png" "$suite: groups that give gradient (mean over seeds)" "learner step" \
  "fraction of groups kept" kept.tsv "1:2" linespoints

# Final success of a method: per seed the mean of its last two evaluations (one evaluation of
# 32 episodes is noisy), then mean and sd over seeds; its step is the earliest last step of any
# seed. Prints "step mean sd".
final_of() {
  sort -k1,1 -k2,2n "$tmp/$1.raw.tsv" | awk -F'\t' '
    $2 > 0 { if ($1 != seed) { if (seed != "") emit(); seed = $1; a = b = ""; last = 0 } a = b; b = $4; last = $2 }
    function emit() { v = (a == "" ? b : (a + b) / 2); s += v; q += v * v; n++; if (minlast == "" || last < minlast) minlast = last }
    END { if (seed != "") emit(); if (!n) { print "0 nan -"; exit }
          m = s / n; sd = n > 1 ? sprintf("%.3f", sqrt((q - s * s / n) / (n - 1))) : "-"; printf "%d %.4f %s\n", minlast, m, sd }'
}
# Seeds with an evaluation after step 0 (a run just started has none: not counted yet).
seeds_of() { awk -F'\t' '$2 > 0 {print $1}' "$tmp/$1.raw.tsv" | sort -u | grep -c . || true; }
first_reach() { awk -F'\t' -v t="$2" '$1 > 0 && $3 + 1e-9 >= t {print $1; exit}' "$tmp/$1.eval.tsv"; }
curve_mean() { awk -F'\t' '$1 > 0 {s += $3; n++} END {if (n) printf "%.3f", s / n; else print "nan"}' "$tmp/$1.eval.tsv"; }
# The suite's instructions, one per line (SUITE a name in tasks/suites or a YAML path).
suite_file="$suite"
[ -f "$suite_file" ] || suite_file="$(dirname "${BASH_SOURCE[0]}")/../tasks/suites/$suite.yaml"
suite_goals="$(sed -n 's/.*instruction: *\([^}]*[^ }]\) *}.*/\1/p' "$suite_file" 2>/dev/null | tr 'A-Z' 'a-z')"
# Of a method's hindsight relabels (metrics.jsonl `hindsight`, all seeds), how many name a goal
# of the suite: "in/all (pct)", or "-" for a method without relabels.
relabels_in_suite() {
  local all inside
  all=$(cat "$sdir/$1"/seed*/metrics.jsonl 2>/dev/null | jq -r '.hindsight[]?.hindsight' | tr 'A-Z' 'a-z')
  [ -n "$all" ] || { echo "-"; return; }
  inside=$(grep -cxF -f <(printf '%s\n' "$suite_goals") <<< "$all" || true)
  awk -v i="$inside" -v n="$(wc -l <<< "$all")" 'BEGIN {printf "%d/%d (%.0f %%)", i, n, 100 * i / n}'
}
# The hindsight ratio's quantiles (metrics.jsonl ratio_hindsight_q), each the median over the
# steps with hindsight groups of all seeds: "q10 / q50 / q90", or "-" without such steps.
ratio_quantiles() {
  cat "$sdir/$1"/seed*/metrics.jsonl 2>/dev/null | jq -s -r '
    [.[] | select((.groups_hindsight // 0) > 0 and .ratio_hindsight_q != null) | .ratio_hindsight_q] as $q
    | def med(i): ($q | map(.[i]) | sort) as $v | $v[($v | length) / 2 | floor];
      if ($q | length) == 0 then "-" else "\(med(0)) \(med(1)) \(med(2))" end' |
    awk '$1 == "-" {print "-"; next} {printf "%.2f / %.2f / %.2f\n", $1, $2, $3}'
}
# A method's GRPO reference: "grpo" plus the method's dual-clip and noise options, when that
# method is in the report, else "grpo".
ref_of() {
  local base="${1%%-*}" opts opt cand="grpo"
  [ "$base" = grpo ] && { echo "$1"; return; }
  IFS=- read -ra opts <<< "${1#"$base"}"
  for opt in "${opts[@]}"; do [[ "$opt" =~ ^(dual|std)[0-9.]+$ ]] && cand+="-$opt"; done
  in_report "$cand" && echo "$cand" || echo grpo
}
# in_report METHOD: METHOD is one of the report's methods and has runs (plots/ may hold files
# of methods an earlier report had).
in_report() {
  local m
  for m in "${methods[@]}"; do [ "$m" = "$1" ] && [ -s "$tmp/$m.raw.tsv" ] && return 0; done
  return 1
}
kept_mean() { awk -F'\t' '{s += $3; n++} END {if (n) printf "%.2f", s / n; else print "nan"}' "$tmp/$1.keptraw.tsv"; }

# Per task, each method's success at its seeds' last evaluations (mean over seeds).
per_task_table() {
  local m sd
  for m in "${methods[@]}"; do
    for sd in "$sdir/$m"/seed*; do lfh_latest_eval "$m" "$sd"/eval/step_*.json; done
  done | lfh_task_table "at each seed's last evaluation (mean over seeds)"
}

# Each reference's final success and the first step its own mean curve reaches it ("" when it
# has no runs, or a final of 0, where neither is defined).
declare -A ref_final ref_t
for m in "${methods[@]}"; do
  r=$(ref_of "$m")
  [ -n "${ref_final[$r]+set}" ] && continue
  ref_final[$r]=""
  ref_t[$r]=""
  in_report "$r" && ref_final[$r]=$(final_of "$r" | awk '$1 > 0 {print $2}')
  if [ -n "${ref_final[$r]}" ] && awk -v s="${ref_final[$r]}" 'BEGIN {exit !(s > 0)}'; then
    ref_t[$r]=$(first_reach "$r" "${ref_final[$r]}")
  fi
done
{
  echo "# $(basename "$run_dir") / $suite"
  echo
  echo "Initial policy on $suite: $init_mean (mean over its evaluations)."
  echo
  echo "| method | seeds | last step (all seeds) | final success (last 2 evals), mean ± sd over seeds | mean success over all evals (area) | mean groups kept | relabels naming a goal of the suite | hindsight r~ q10 / q50 / q90 | GRPO reference | first step the mean reaches the reference's final | ratio t_ref / t |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  last_steps=""  # each row's last step: more than one value means runs in progress
  for m in "${methods[@]}"; do
    [ -s "$tmp/$m.raw.tsv" ] || continue
    read -r step mean sd <<< "$(final_of "$m")"
    [ "$step" -gt 0 ] || continue
    last_steps+="$step"$'\n'
    r=$(ref_of "$m")
    t=""
    [ -n "${ref_t[$r]}" ] && t=$(first_reach "$m" "${ref_final[$r]}")
    ratio="-"
    [ -n "${ref_t[$r]}" ] && [ -n "$t" ] && ratio=$(awk -v a="${ref_t[$r]}" -v b="$t" 'BEGIN {printf "%.2f", a / b}')
    echo "| $m | $(seeds_of "$m") | $step | $(printf '%.3f' "$mean") ± $sd | $(curve_mean "$m") | $(kept_mean "$m") | $(relabels_in_suite "$m") | $(ratio_quantiles "$m") | $r | ${t:--} | $ratio |"
  done
  echo
  for r in $(printf '%s\n' "${!ref_final[@]}" | sort); do
    if ! in_report "$r"; then
      echo "No $r run yet: no reference for the step and ratio columns of the methods against it."
    elif [ -z "${ref_t[$r]}" ]; then
      echo "$r's final mean success is ${ref_final[$r]:-0}: the step and ratio columns against it are undefined."
    else
      echo "$r's final success ${ref_final[$r]}, first reached by its mean curve at step ${ref_t[$r]}."
    fi
  done
  [ "$(printf '%s' "$last_steps" | sort -un | wc -l)" -le 1 ] ||
    echo "Runs still in progress are listed at their last evaluated step (the third column)."
  echo
  per_task_table
  echo
  echo "Plots: success.png, groups_kept.png$([ -x "$compare" ] && echo ", success_se.png")."
  # The statistics (lfh-compare, when built): standard errors, intervals, paired differences.
  if [ -x "$compare" ]; then
    echo
    "$compare" --run-dir "$run_dir" --suite "$suite" --methods "${methods[@]}" --curves "$tmp" ||
      echo "(lfh-compare failed: see the report's stderr)"
  fi
} > "$sdir/summary.md"
if [ -x "$compare" ]; then
  lfh_plot "$sdir/success_se.png" "$suite: frozen-policy success (mean ± standard error over seeds)" "learner step" \
    "success rate" se.tsv "1:2:3:4" yerrorlines
fi
cat "$sdir/summary.md"
