#!/usr/bin/env bash
# A relabeler that dies mid-run (SIGKILL) does not cost the learner its hindsight timeout per
# step: the learner says at once that none is alive, trains those groups without an answer
# (counted as "missing"), and when a relabeler is started again it says so and the groups are
# answered again.
# Usage: test_dead_relabeler.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
cat > "$dir/c.yaml" << YAML
experiment: deadrl-$$
transport: {domain_id: 55}
policy: {image_size: 64, stem_channels: [16, 32, 32], film_blocks: 2, hidden: 128, log_std: -1.2, log_std_min: -3.0}
learner: {algorithm: lfh, groups_per_step: 2, epochs: 1, micro_batch: 64, global_batch: 128, steps: 0,
          checkpoint_every: 100, hindsight_timeout_s: 300}
actor: {suite: heldout_compose, k: 2, groups_per_version: 2, max_steps: 6, seed: 3}
relabeler: {mode: lfh, selection: all, backend: oracle}
YAML
cfg=(--config "$dir/c.yaml")
export LFH_TORCH_THREADS=1
start() {  # start LOG CMD...: the pid in $started
  local log="$1"
  shift
  "$@" >> "$dir/$log" 2>&1 &
  started=$!
  pids+=($started)
}
steps() { [ -s "$dir/metrics.jsonl" ] && wc -l < "$dir/metrics.jsonl" || echo 0; }
wait_steps() {  # wait_steps N SECONDS WHAT
  for _ in $(seq 1 $(($2 * 2))); do
    [ "$(steps)" -ge "$1" ] && return 0
    kill -0 "$learner" 2> /dev/null || fail "the learner ended: $(tail -n 5 "$dir/learner.log")"
    sleep 0.5
  done
  fail "$3: no step $1 within $2 s: $(tail -n 5 "$dir/learner.log")"
}
start learner.log "$bin/lfh-learner" "${cfg[@]}" train --init "$src/data/base_policy" --checkpoint-dir "$dir/ck" \
  --metrics "$dir/metrics.jsonl"
learner=$started
start relabeler.log "$bin/lfh-relabeler" "${cfg[@]}"
relabeler=$started
start actor.log "$bin/lfh-actor" "${cfg[@]}" --id 1
wait_steps 2 120 "with a relabeler"
jq -se 'all(.relabel.missing == null)' "$dir/metrics.jsonl" > /dev/null ||
  fail "answers went missing while the relabeler ran: $(jq -c .relabel "$dir/metrics.jsonl")"

kill -KILL "$relabeler"
at=$(steps)
# Three steps without a relabeler in far less than one hindsight timeout (300 s).
wait_steps $((at + 3)) 90 "without a relabeler"
grep -q "no relabeler is alive in experiment 'deadrl-$$' (relabelers: relabeler.* SILENT" "$dir/learner.log" ||
  fail "the learner did not say the relabeler is gone: $(grep -i relabeler "$dir/learner.log" | tail -n 3)"
[ "$(grep -c "no relabeler is alive" "$dir/learner.log")" -eq 1 ] || fail "the outage is reported more than once"
jq -se "map(select(.step > $((at + 1)))) | length > 0 and all(.relabel.missing == 2)" "$dir/metrics.jsonl" > /dev/null ||
  fail "the steps of the outage do not count their groups as missing: $(jq -c .relabel "$dir/metrics.jsonl")"

start relabeler2.log "$bin/lfh-relabeler" "${cfg[@]}"
for _ in $(seq 1 120); do grep -q "a relabeler is answering again" "$dir/learner.log" && break; sleep 0.5; done
back=$(grep -o "step [0-9]*: a relabeler is answering again" "$dir/learner.log" | grep -o "[0-9]*" | head -n 1)
[ -n "$back" ] || fail "the learner did not say the relabeler is back: $(tail -n 3 "$dir/learner.log")"
# The groups that arrive once the learner has heard it are answered (the first step after may
# still hold one that came before its reader had matched the actor).
wait_steps $((back + 5)) 120 "after the relabeler came back"
jq -se "map(select(.step > $((back + 1)))) | length > 0 and all(.relabel.missing == null)" "$dir/metrics.jsonl" \
  > /dev/null || fail "groups stay unanswered after the relabeler came back (step $back): $(jq -c .relabel "$dir/metrics.jsonl")"

kill -INT "$learner"
rc=0
wait "$learner" || rc=$?
[ "$rc" -eq 0 ] || [ "$rc" -eq 130 ] || fail "the learner exited with $rc on SIGINT"
echo "test_dead_relabeler: passed ($(steps) steps)"
