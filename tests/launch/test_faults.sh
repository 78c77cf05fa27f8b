#!/usr/bin/env bash
# Faults as a tested property: a tiny LfH run of a plan run by lfh-experiment with its
# supervision restarting (supervision.restart) while a seeded schedule kills (SIGKILL) and stops (SIGSTOP: a
# hung process, found from its heartbeat) the learner, the actor and the relabeler, each both
# ways, at points the seed draws. The run must finish with every step's metrics line exactly
# once, version = step, and no process of it left behind. Checkpoints are kept only at the end
# (checkpoint_every 1000): a killed learner resumes from its resume point, the newest completed
# step. Prints the figures (faults injected, recovered, time from each fault to the run's next
# step) for docs/PERFORMANCE.md.
# Usage: test_faults.sh BIN_DIR SOURCE_DIR [SEED] [FAULTS]
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
seed="${3:-7}" faults="${4:-6}" steps=90
RANDOM=$seed
part="faults-$$"
cat > "$dir/c.yaml" << YAML
experiment: $part
transport: {domain_id: 59}
policy: {image_size: 64, stem_channels: [16, 32, 32], film_blocks: 2, hidden: 128, log_std: -1.2, log_std_min: -3.0}
learner: {algorithm: lfh, groups_per_step: 2, epochs: 1, micro_batch: 64, global_batch: 128, steps: $steps,
          checkpoint_every: 1000, hindsight_timeout_s: 20}
actor: {suite: heldout_compose, k: 2, groups_per_version: 2, max_steps: 6, seed: 3}
relabeler: {mode: lfh, selection: all, backend: oracle}
YAML
# The launcher: a plan of one run, supervised with restarts, no evaluations.
cat > "$dir/plan.yaml" << YAML
config: $dir/c.yaml
init: $src/data/base_policy
suites: [heldout_compose]
seeds: [3]
methods: [lfh]
evaluate: false
torch_threads: 1
supervision: {restart: true, stale_s: 8, restart_cap_s: 2, stop_s: 20}
YAML
rd="$dir/runs/faults/heldout_compose/lfh/seed3"
"$bin/lfh-experiment" run "$dir/plan.yaml" --experiment faults --runs "$dir/runs" --no-report > "$dir/launcher.log" 2>&1 &
launcher=$!
pids+=($launcher)
on_fail() { tail -n 20 "$dir/launcher.log"; }

steps_done() { [ -s "$rd/metrics.jsonl" ] && wc -l < "$rd/metrics.jsonl" || echo 0; }
pid_of() { pgrep -f "lfh-$1 --config $rd/config.yaml" | head -n 1; }
injected=0 recovered=0
: > "$dir/faults.tsv"
while [ "$injected" -lt "$faults" ] && kill -0 "$launcher" 2> /dev/null; do
  sleep $((2 + RANDOM % 5))
  [ "$(steps_done)" -lt $((steps - 2)) ] || break  # leave the last steps to finish
  # Every role gets each kind: kills in the first round, stops in the second; the points are
  # the seed's.
  roles=(learner actor relabeler)
  role=${roles[$((injected % 3))]}
  kind=$([ $((injected / 3 % 2)) = 0 ] && echo kill || echo stop)
  p=$(pid_of "$role") || true
  [ -n "$p" ] || continue  # between a death and its restart
  at=$(steps_done)
  if [ "$kind" = kill ]; then kill -KILL "$p"; else kill -STOP "$p"; fi
  injected=$((injected + 1))
  printf '%s\t%s\t%s\t%s\n' "$(date +%s.%N)" "$role" "$kind" "$at" >> "$dir/faults.tsv"
  echo "fault $injected: $kind $role (pid $p) after step $at"
  # Recovered: the run makes its next step.
  for _ in $(seq 1 300); do
    [ "$(steps_done)" -gt "$at" ] && break
    kill -0 "$launcher" 2> /dev/null || fail "the launcher ended after fault $injected"
    sleep 0.5
  done
  [ "$(steps_done)" -gt "$at" ] || fail "no step within 150 s of fault $injected ($kind $role)"
  recovered=$((recovered + 1))
  echo "$(date +%s.%N)" >> "$dir/recovered.txt"
done
for _ in $(seq 1 600); do kill -0 "$launcher" 2> /dev/null || break; sleep 0.5; done
kill -0 "$launcher" 2> /dev/null && fail "the run did not finish"
wait "$launcher" || fail "the launcher exited with code $?"
[ "$injected" -ge 3 ] || fail "only $injected faults were injected (the run was too quick for the schedule)"
jq -se --argjson n $steps '[.[].step] == [range(1; $n + 1)]' "$rd/metrics.jsonl" > /dev/null ||
  fail "steps not exactly once: $(jq -c .step "$rd/metrics.jsonl" | tr '\n' ' ')"
jq -se 'all(.version == .step)' "$rd/metrics.jsonl" > /dev/null ||
  fail "version != step: $(jq -c '[.step, .version]' "$rd/metrics.jsonl" | tr '\n' ' ')"
left=$(pgrep -f -- "$rd/config.yaml" || true)
[ -z "$left" ] || fail "processes left behind: $left"
restarts=$(grep -c "starting it again" "$dir/launcher.log" || true)
times=$(paste <(cut -f1 "$dir/faults.tsv") "$dir/recovered.txt" | awk '{ printf "%.0f ", $2 - $1 }')
echo "test_faults: ok (seed $seed: $injected faults injected: $(cut -f2,3 "$dir/faults.tsv" | tr '\t\n' ' ;'), $recovered recovered," \
  "$restarts restarts by the supervision; seconds from each fault to the next step: $times; $steps steps exactly once, version = step)"
