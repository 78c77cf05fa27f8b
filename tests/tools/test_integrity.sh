#!/usr/bin/env bash
# Groups that cannot be confused, over DDS with real processes: an actor started with another K
# than the run's is refused by the learner (one line naming the setting and both values, the
# count in its heartbeat and metrics-free waiting) and stops by itself after three refusals with
# the learner's reason; a second actor with the id of a live one refuses to start, naming the
# first, while lfh-status lists the first.
# Usage: test_integrity.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
on_fail() { for f in learner actor_k2 actor1 twin status; do echo "--- $f"; tail -n 8 "$dir/$f.log" 2> /dev/null; done; }
cat > "$dir/c.yaml" << YAML
experiment: integrity-$$
transport: {domain_id: 53}
learner: {algorithm: grpo, groups_per_step: 2, epochs: 1, micro_batch: 64, global_batch: 128, steps: 0,
          checkpoint_every: 100}
actor: {suite: heldout_compose, k: 4, max_steps: 4, seed: 3}
YAML
cfg=(--config "$dir/c.yaml")
export LFH_TORCH_THREADS=1
"$bin/lfh-learner" "${cfg[@]}" train --init "$src/data/base_policy" --checkpoint-dir "$dir/ck" \
  --metrics "$dir/metrics.jsonl" > "$dir/learner.log" 2>&1 &
pids+=($!)

# An actor with --k 2 in a K = 4 run: refused, told, and it stops.
"$bin/lfh-actor" "${cfg[@]}" --id 7 --k 2 > "$dir/actor_k2.log" 2>&1 &
k2=$!
pids+=($k2)
for _ in $(seq 1 360); do kill -0 "$k2" 2> /dev/null || break; sleep 0.5; done
! kill -0 "$k2" 2> /dev/null || fail "the K = 2 actor is still rolling after 180 s"
rc=0
wait "$k2" || rc=$?
[ "$rc" != 0 ] || fail "the refused actor exited 0"
grep -q "actor7's groups are refused: they were rolled under other settings than this learner's (actor.k: 2 in the group, 4 here" \
  "$dir/learner.log" || fail "the learner did not name the setting and both values"
[ "$(grep -c "actor7's groups are refused" "$dir/learner.log")" -eq 1 ] || fail "the refusal is logged per group, not per actor"
grep -q "the learner (learner0 on .*) refused [3-9] of this actor's groups (refusing actor7's groups: actor.k: 2 in the group, 4 here)" \
  "$dir/actor_k2.log" || fail "the actor did not stop with the learner's reason"
[ ! -s "$dir/metrics.jsonl" ] || fail "the learner trained a step on the refused groups: $(cat "$dir/metrics.jsonl")"

# Two actors with one id: the second refuses to start, naming the first.
"$bin/lfh-actor" "${cfg[@]}" --id 1 > "$dir/actor1.log" 2>&1 &
first=$!
pids+=($first)
for _ in $(seq 1 240); do grep -q "groups of K=4" "$dir/actor1.log" && break; sleep 0.5; done
grep -q "groups of K=4" "$dir/actor1.log" || fail "the first actor did not start"
rc=0
"$bin/lfh-actor" "${cfg[@]}" --id 1 > "$dir/twin.log" 2>&1 || rc=$?
[ "$rc" != 0 ] || fail "a second actor1 ran"
grep -q "actor1 already runs in this experiment (pid $first on " "$dir/twin.log" ||
  fail "the second copy did not name the first: $(tail -n 3 "$dir/twin.log")"
kill -0 "$first" 2> /dev/null || fail "the first actor1 stopped"
"$bin/lfh-status" "${cfg[@]}" > "$dir/status.log" 2>&1 || true
grep -q "^actor  *1 " "$dir/status.log" || fail "lfh-status does not list actor1: $(cat "$dir/status.log")"
for _ in $(seq 1 240); do [ -s "$dir/metrics.jsonl" ] && break; sleep 0.5; done
jq -e '.groups_by_actor == {"actor1": 2} and .refused_settings >= 3' "$dir/metrics.jsonl" > /dev/null ||
  fail "the first step is not actor1's alone, or the refusals are not counted: $(head -c 600 "$dir/metrics.jsonl")"
echo "test_integrity: passed"
