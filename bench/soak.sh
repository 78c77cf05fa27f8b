#!/usr/bin/env bash
# The soak: a tiny LfH run of many steps (learner, actor, relabeler on loopback) with the resident
# memory of every process sampled every few seconds. Writes OUT/soak.tsv (time, step, RSS MiB per
# process) and OUT/soak.png, and prints each process's RSS after the warm-up (the first fifth of
# the steps) and at the end, with the growth in between: a leak shows as growth that does not
# level off. The actor's anonymous resident memory (heap, not mapped files) is its own column.
# LFH_SOAK_HEAPTRACK=1 runs the actor under heaptrack (OUT/actor.zst) and appends heaptrack's
# counts to OUT/soak.txt: a leak grows the leaked allocations with the steps, the allocator
# keeping freed pages grows the RSS alone.
# Usage: [LFH_SOAK_HEAPTRACK=1] bench/soak.sh BIN_DIR SOURCE_DIR OUT [STEPS]
set -euo pipefail
bin="$(cd "$1" && pwd)" src="$(cd "$2" && pwd)" out="$3" steps="${4:-300}"
mkdir -p "$out"
wrap=()  # what the actor runs under: nothing, or heaptrack (checked before anything starts)
if [ "${LFH_SOAK_HEAPTRACK:-0}" = 1 ]; then
  command -v heaptrack > /dev/null || { echo "soak: LFH_SOAK_HEAPTRACK=1 needs heaptrack (apt-get install heaptrack)" >&2; exit 2; }
  wrap=(heaptrack -o "$out/actor")
fi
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
"${wrap[@]}" "$bin/lfh-actor" --config "$dir/c.yaml" 2> "$dir/actor.log" &
actor=$!
pids+=($actor)
# Under heaptrack the actor is the wrapper's child: signals and /proc go to it, once it exists.
actor_pid() {
  [ ${#wrap[@]} = 0 ] && { echo "$actor"; return; }
  pgrep -P "$actor" -x lfh-actor || echo "$actor"
}
rss() { awk -v k="${2:-VmRSS}:" '$1 == k { printf "%.1f", $2 / 1024 }' "/proc/$1/status" 2> /dev/null || echo nan; }
printf 'time_s\tstep\tlearner\tactor\trelabeler\tactor_anon\n' > "$out/soak.tsv"
t0=$(date +%s)
shown=0
while kill -0 "$learner" 2> /dev/null; do
  step=$([ -s "$dir/metrics.jsonl" ] && wc -l < "$dir/metrics.jsonl" || echo 0)
  a=$(actor_pid)
  printf '%d\t%d\t%s\t%s\t%s\t%s\n' $(($(date +%s) - t0)) "$step" "$(rss $learner)" "$(rss "$a")" "$(rss $relabeler)" \
    "$(rss "$a" RssAnon)" >> "$out/soak.tsv"
  if [ $((step / 100)) -gt $((shown / 100)) ]; then echo "soak: step $step/$steps"; fi
  shown=$step
  sleep 5
done
wait "$learner" || { echo "soak: the learner failed: $(tail -n 3 "$dir/learner.log")" >&2; exit 1; }
a=$(actor_pid)
pids+=("$a")
gnuplot << GP
set terminal pngcairo size 1000,600 font "DejaVu Sans,11" noenhanced
set output '$out/soak.png'
set title 'soak: resident memory of each process over $steps learner steps (tiny LfH run)'
set xlabel 'learner step'
set ylabel 'RSS (MiB)'
set grid
set key outside right top
plot '$out/soak.tsv' using 2:3 with lines lw 2 title 'lfh-learner', '' using 2:4 with lines lw 2 title 'lfh-actor', \
     '' using 2:5 with lines lw 2 title 'lfh-relabeler', '' using 2:6 with lines lw 2 dt 2 title 'lfh-actor, anonymous'
GP
awk -F'\t' -v warm=$((steps / 5)) 'NR > 1 && $2 >= warm && !w { for (c = 3; c <= 6; c++) a[c] = $c; w = 1 }
  NR > 1 { for (c = 3; c <= 6; c++) z[c] = $c }
  NR == 1 { for (c = 3; c <= 6; c++) n[c] = $c }
  END { for (c = 3; c <= 6; c++) printf "soak: %-10s %7.1f MiB after step %d, %7.1f MiB at the end (%+.1f MiB, %+.1f %%)\n", n[c], a[c], warm, z[c], z[c] - a[c], 100 * (z[c] - a[c]) / a[c] }' \
  "$out/soak.tsv" | tee "$out/soak.txt"
if [ ${#wrap[@]} -gt 0 ]; then  # stop the actor so heaptrack writes its totals, then report them
  kill -INT "$a" 2> /dev/null || true
  wait "$actor" || true
  grep -A3 '^heaptrack stats' "$dir/actor.log" | tail -n 3 |
    awk -F: '{ gsub(/^[ \t]+/, "", $1); gsub(/[ \t]/, "", $2); print "soak: heaptrack " $1 ": " $2 }' | tee -a "$out/soak.txt"
fi
