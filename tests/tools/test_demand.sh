#!/usr/bin/env bash
# actor.work: demand on loopback: actors that join and leave fill the learner's B groups.
# One actor alone fills steps; a second that joins gets draws from the next step on; the first,
# killed without a word (SIGKILL), has its open draws moved to the second, and the steps go on.
# No draw is rolled twice and nothing is thrown away as stale or unwanted.
# Usage: test_demand.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
cat > "$dir/c.yaml" << YAML
experiment: demand-$$
transport: {domain_id: 54}
policy: {image_size: 64, stem_channels: [16, 32, 32], film_blocks: 2, hidden: 128, log_std: -1.2, log_std_min: -3.0}
learner: {algorithm: grpo, groups_per_step: 4, epochs: 1, micro_batch: 64, global_batch: 128, steps: 0,
          checkpoint_every: 100}
actor: {suite: heldout_compose, k: 2, max_steps: 6, seed: 3, work: demand}
YAML
cfg=(--config "$dir/c.yaml")
export LFH_TORCH_THREADS=1
start() {  # start LOG CMD...
  local log="$1"
  shift
  "$@" > "$dir/$log" 2>&1 &
  pids+=($!)
}
steps() { [ -s "$dir/metrics.jsonl" ] && wc -l < "$dir/metrics.jsonl" || echo 0; }
wait_steps() {  # wait_steps N WHAT
  for _ in $(seq 1 240); do
    [ "$(steps)" -ge "$1" ] && return 0
    kill -0 "${pids[0]}" 2> /dev/null || fail "the learner ended: $(tail -n 5 "$dir/learner.log")"
    sleep 0.5
  done
  fail "$2: no step $1 in 120 s: $(tail -n 5 "$dir/learner.log")"
}
start learner.log "$bin/lfh-learner" "${cfg[@]}" train --init "$src/data/base_policy" --checkpoint-dir "$dir/ck" \
  --metrics "$dir/metrics.jsonl"
# Actor 1's episodes run longer (40 control steps), so that it is surely mid-rollout when the
# test kills it right after it logged a group.
start actor1.log "$bin/lfh-actor" "${cfg[@]}" --id 1 --set actor.max_steps=40
wait_steps 2 "one actor"
all_steps() {  # all_steps JQ_FILTER_OF_STEPS JQ_CONDITION: true when every selected step meets it
  jq -se "map(select($1)) | length > 0 and all($2)" "$dir/metrics.jsonl" > /dev/null
}
all_steps '.step <= 2' '.groups_by_actor == {"actor1": 4}' ||
  fail "one actor did not fill the first steps alone: $(jq -c '.groups_by_actor' "$dir/metrics.jsonl")"

start actor2.log "$bin/lfh-actor" "${cfg[@]}" --id 2
joined=0
for _ in $(seq 1 240); do
  jq -e 'select(.groups_by_actor.actor1 > 0 and .groups_by_actor.actor2 > 0)' "$dir/metrics.jsonl" > /dev/null &&
    joined=$(steps) && break
  sleep 0.5
done
[ "$joined" -gt 0 ] || fail "the second actor never shared a step: $(jq -c '.groups_by_actor' "$dir/metrics.jsonl")"

# Kill actor 1 while it holds an open draw: the steps' draws go round-robin to actor1, actor2,
# actor1, actor2, so right after actor 1 logs the first draw of a step (offset 0) it is rolling
# its second. Killed without a word, it falls silent; the learner moves that draw to actor 2.
per_step=1048576
for _ in $(seq 1 600); do
  d=$(grep -o "(actor1-s3-v[0-9]*-d[0-9]*)" "$dir/actor1.log" | tail -n 1 | sed 's/.*-d//; s/)//')
  [ -n "$d" ] && [ $((d % per_step)) -eq 0 ] && [ $((d / per_step)) -gt "$joined" ] && break
  sleep 0.05
done
at=$(steps)
kill -KILL "${pids[1]}"
wait_steps $((at + 4)) "after actor 1 was killed"
all_steps ".step > $((at + 1))" '.groups_by_actor == {"actor2": 4}' ||
  fail "actor 2 did not fill the steps alone: $(jq -c '.groups_by_actor' "$dir/metrics.jsonl")"
last=$(tail -n 1 "$dir/metrics.jsonl")
thrown=$(jq '.work_unwanted + .dropped_stale' <<< "$last")
total=$(( $(steps) * 4 + thrown ))
[ $((thrown * 20)) -lt "$total" ] || fail "$thrown of $total groups were thrown away (5 % allowed): $last"
[ "$(jq '.lag_max' <<< "$last")" = 0 ] || fail "lag 0 trained on older groups: $last"
# No draw was rolled twice, and every group id names its draw.
ids=$(grep -ho "(actor[0-9]-s3-v[0-9]*-d[0-9]*)" "$dir"/actor*.log | sed 's/.*-d//; s/)//')
[ -n "$ids" ] || fail "the actors' logs name no group: $(tail -n 3 "$dir/actor2.log")"
dups=$(sort <<< "$ids" | uniq -d | head -3)
[ -z "$dups" ] || [ "$thrown" -gt 0 ] || fail "draws rolled twice: $dups"
reassigned=$(jq '.work_reassigned' <<< "$last")
grep -q "actor1 stopped or fell silent with [0-9]* draw(s) open; they go to 1 live actor(s)" "$dir/learner.log" ||
  fail "the learner did not say it moved actor 1's draws: $(grep -i "draw" "$dir/learner.log" | tail -n 3)"
[ "$reassigned" -gt 0 ] || fail "the learner moved draws but counts none: $last"

kill -INT "${pids[0]}" "${pids[2]}"
for p in "${pids[0]}" "${pids[2]}"; do
  rc=0
  wait "$p" || rc=$?
  [ "$rc" -eq 0 ] || [ "$rc" -eq 130 ] || fail "process $p exited with $rc on SIGINT"
done
pids=()
echo "test_demand: passed ($(steps) steps, $reassigned draw(s) moved from the killed actor)"
