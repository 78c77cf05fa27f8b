#!/usr/bin/env bash
# Plots and the table of run_comparison.sh for one suite:
#   report_comparison.sh RUN_DIR SUITE METHOD...
# Reads RUN_DIR/SUITE/METHOD/seedK/{metrics.jsonl,eval/step_*.json} and the initial policy's
# evaluation (RUN_DIR/SUITE/eval/init*.json); writes into RUN_DIR/SUITE/:
#   success.png      frozen-policy success against rollouts: mean over seeds, min-max bars,
#                    the initial policy's level marked
#   groups_kept.png  mean fraction of groups with gradient per learner step
#   summary.md       per method: seeds, final success mean ± sd, groups kept, the step at which
#                    the mean first reaches GRPO's final mean, and the sample-efficiency ratio
# Needs jq, awk and gnuplot (install_deps.sh).
set -euo pipefail
run_dir="$1"
suite="$2"
shift 2
methods=("$@")
sdir="$run_dir/$suite"
tmp="$sdir/plots"
mkdir -p "$tmp"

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

plot() {  # plot OUT TITLE XLABEL YLABEL SUFFIX USING STYLE [extra]
  local out="$1" title="$2" xl="$3" yl="$4" suffix="$5" using="$6" style="$7" extra="${8:-}"
  local cmd="" sep=""
  for m in "${methods[@]}"; do
    [ -s "$tmp/$m.$suffix" ] || continue
    cmd+="$sep'$tmp/$m.$suffix' using $using with $style lw 2 title '$m'"
    sep=", "
  done
  [ -n "$cmd" ] || return 0
  gnuplot <<GP
set terminal pngcairo size 1000,600 font "DejaVu Sans,11"
set output '$out'
set title '$title'
set xlabel '$xl'
set ylabel '$yl'
set yrange [0:1.05]
set grid
set key outside right top
$extra
plot $cmd
GP
}
plot "$sdir/success.png" "$suite: frozen-policy success (mean over seeds, min-max bars)" "rollouts collected" \
  "success rate" eval.tsv "2:3:4:5" yerrorlines \
  "set arrow from graph 0, first $init_mean to graph 1, first $init_mean nohead dt 2 lw 2 lc rgb 'gray'; set label 'initial policy' at graph 0.02, first $init_mean offset 0,0.7"
plot "$sdir/groups_kept.png" "$suite: groups that give gradient (mean over seeds)" "learner step" \
  "fraction of groups kept" kept.tsv "1:2" linespoints

# The last step every seed of a method has evaluated, and the mean / sd there.
final_row() { awk -F'\t' -v want="$2" '$6 == want {row = $0} END {print row}' "$tmp/$1.eval.tsv"; }
seeds_of() { cut -f1 "$tmp/$1.raw.tsv" | sort -u | grep -c . || true; }
final_sd() {  # final_sd METHOD STEP
  awk -F'\t' -v k="$2" '$2 == k {s += $4; q += $4 * $4; n++} END {if (n > 1) printf "%.3f", sqrt((q - s * s / n) / (n - 1)); else print "-"}' "$tmp/$1.raw.tsv"
}
first_reach() { awk -F'\t' -v t="$2" '$1 > 0 && $3 + 1e-9 >= t {print $1; exit}' "$tmp/$1.eval.tsv"; }
kept_mean() { awk -F'\t' '{s += $3; n++} END {if (n) printf "%.2f", s / n; else print "nan"}' "$tmp/$1.keptraw.tsv"; }

grpo_final=""
if [ -s "$tmp/grpo.eval.tsv" ]; then
  row=$(final_row grpo "$(seeds_of grpo)")
  [ -n "$row" ] && grpo_final=$(echo "$row" | cut -f3)
fi
grpo_t=""
[ -n "$grpo_final" ] && awk -v s="$grpo_final" 'BEGIN {exit !(s > 0)}' && grpo_t=$(first_reach grpo "$grpo_final")
{
  echo "# $(basename "$run_dir") / $suite"
  echo
  echo "Initial policy on $suite: $init_mean (mean over its evaluations)."
  echo
  echo "| method | seeds | last step (all seeds) | success there, mean ± sd | mean groups kept | first step at GRPO's final mean | ratio t_GRPO / t |"
  echo "|---|---|---|---|---|---|---|"
  for m in "${methods[@]}"; do
    [ -s "$tmp/$m.eval.tsv" ] || continue
    ns=$(seeds_of "$m")
    row=$(final_row "$m" "$ns")
    [ -n "$row" ] || continue
    step=$(echo "$row" | cut -f1)
    mean=$(echo "$row" | cut -f3)
    t=""
    [ -n "$grpo_t" ] && t=$(first_reach "$m" "$grpo_final")
    ratio="-"
    [ -n "$grpo_t" ] && [ -n "$t" ] && ratio=$(awk -v a="$grpo_t" -v b="$t" 'BEGIN {printf "%.2f", a / b}')
    echo "| $m | $ns | $step | $(printf '%.3f' "$mean") ± $(final_sd "$m" "$step") | $(kept_mean "$m") | ${t:--} | $ratio |"
  done
  echo
  if [ -z "$grpo_final" ]; then
    echo "No GRPO run yet: no reference for the step and ratio columns."
  elif [ -z "$grpo_t" ]; then
    echo "GRPO's final mean success is $grpo_final: the step and ratio columns are undefined."
  else
    echo "GRPO's final mean success $grpo_final, first reached by GRPO's mean at step $grpo_t."
  fi
  echo
  echo "Plots: success.png, groups_kept.png."
} > "$sdir/summary.md"
cat "$sdir/summary.md"
