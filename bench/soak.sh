#!/usr/bin/env bash
# The soak: a tiny LfH run of many steps (learner, actor, relabeler on loopback) with the resident
# memory of every process sampled every few seconds. Writes OUT/soak.tsv (time, step, RSS MiB per
# process) and OUT/soak.png, and prints each process's RSS after the warm-up (the first fifth of
# the steps) and at the end, with the growth in between: a leak shows as growth that does not
# level off.
# Usage: bench/soak.sh BIN_DIR SOURCE_DIR OUT [STEPS]
set -euo pipefail
bin="$(cd "$1" && pwd)" src="$(cd "$2" && pwd)" out="$3" steps="${4:-300}"
mkdir -p "$out"
dir="$(mktemp -d)"
pids=()
trap 'for p in "${pids[@]}"; do kill -INT "$p" 2> /dev/null || true; done; sleep 2; rm -rf "$dir"' EXIT
cat > "$dir/c.yaml" << YAML
experiment: soak-$$
transport: {domain_id: 60}
learner: {algorithm: lfh, groups_per_step: 2, epochs: 1, micro_batch: 64, global_batch: 128, steps: $steps,
          checkpoint_every: 1, hindsight_timeout_s: 30}
actor: {suite: heldout_compose, k: 2, groups_per_version: 2, max_steps: 6, seed: 3}
relabeler: {mode: lfh, selection: all, backend: oracle}
YAML
export LFH_TORCH_THREADS=1
"$bin/lfh-learner" --config "$dir/c.yaml" train --init "$src/data/base_policy" --checkpoint-dir "$dir/ck" \
  --metrics "$dir/metrics.jsonl" 2> "$dir/learner.log" &
learner=$!
pids+=($learner)
"$bin/lfh-relabeler" --config "$dir/c.yaml" 2> "$dir/relabeler.log" &
relabeler=$!
pids+=($relabeler)
"$bin/lfh-actor" --config "$dir/c.yaml" 2> "$dir/actor.log" &
actor=$!
pids+=($actor)
rss() { awk '/VmRSS/ { printf "%.1f", $2 / 1024 }' "/proc/$1/status" 2> /dev/null || echo nan; }
printf 'time_s\tstep\tlearner\tactor\trelabeler\n' > "$out/soak.tsv"
t0=$(date +%s)
shown=0
while kill -0 "$learner" 2> /dev/null; do
  step=$([ -s "$dir/metrics.jsonl" ] && wc -l < "$dir/metrics.jsonl" || echo 0)
  printf '%d\t%d\t%s\t%s\t%s\n' $(($(date +%s) - t0)) "$step" "$(rss $learner)" "$(rss $actor)" "$(rss $relabeler)" >> "$out/soak.tsv"
  if [ $((step / 100)) -gt $((shown / 100)) ]; then echo "soak: step $step/$steps"; fi
  shown=$step
  sleep 5
done
wait "$learner" || { echo "soak: the learner failed: $(tail -n 3 "$dir/learner.log")" >&2; exit 1; }
gnuplot << GP
set terminal pngcairo size 1000,600 font "DejaVu Sans,11" noenhanced
set output '$out/soak.png'
set title 'soak: resident memory of each process over $steps learner steps (tiny LfH run)'
set xlabel 'learner step'
set ylabel 'RSS (MiB)'
set grid
set key outside right top
plot '$out/soak.tsv' using 2:3 with lines lw 2 title 'lfh-learner', '' using 2:4 with lines lw 2 title 'lfh-actor', \
     '' using 2:5 with lines lw 2 title 'lfh-relabeler'
GP
awk -F'\t' -v warm=$((steps / 5)) 'NR > 1 && $2 >= warm && !w { for (c = 3; c <= 5; c++) a[c] = $c; w = 1 }
  NR > 1 { for (c = 3; c <= 5; c++) z[c] = $c }
  NR == 1 { for (c = 3; c <= 5; c++) n[c] = $c }
  END { for (c = 3; c <= 5; c++) printf "soak: %-9s %7.1f MiB after step %d, %7.1f MiB at the end (%+.1f MiB, %+.1f %%)\n", n[c], a[c], warm, z[c], z[c] - a[c], 100 * (z[c] - a[c]) / a[c] }' \
  "$out/soak.tsv" | tee "$out/soak.txt"
