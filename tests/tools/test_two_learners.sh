#!/usr/bin/env bash
# A second learner in one experiment (a copy of a launch, a stranger's run): each learner names
# the other in a warning while it waits, once, and both keep serving until SIGINT; a lone
# learner says nothing.
# Usage: test_two_learners.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
learner() {
  LFH_TORCH_THREADS=1 "$bin/lfh-learner" --domain 53 --experiment "two-$$" --id "$1" train --init "$src/data/base_policy" \
    --checkpoint-dir "$dir/ck$1" --metrics "$dir/m$1.jsonl" 2> "$dir/l$1.log" &
  pids+=($!)
}
# Alone, a learner hears its own heartbeat and says nothing.
learner 1
for _ in $(seq 1 30); do grep -q "waiting for" "$dir/l1.log" && break; sleep 1; done
sleep 3
! grep -q "another learner" "$dir/l1.log" || fail "a lone learner warned of itself: $(grep "another learner" "$dir/l1.log")"
learner 2
for _ in $(seq 1 60); do
  grep -q "another learner" "$dir/l1.log" && grep -q "another learner" "$dir/l2.log" && break
  sleep 1
done
grep -q "another learner publishes in this experiment: learner2 on .*pid ${pids[1]}" "$dir/l1.log" ||
  fail "learner 1 did not name learner 2: $(tail -n 3 "$dir/l1.log")"
grep -q "another learner publishes in this experiment: learner1 on .*pid ${pids[0]}" "$dir/l2.log" ||
  fail "learner 2 did not name learner 1: $(tail -n 3 "$dir/l2.log")"
sleep 3
[ "$(grep -c "another learner" "$dir/l1.log")" -eq 1 ] || fail "the warning repeats: $(grep "another learner" "$dir/l1.log")"
for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null || fail "a learner stopped on the warning"; done
kill -INT "${pids[@]}"
for p in "${pids[@]}"; do
  rc=0
  wait "$p" || rc=$?
  [ "$rc" -eq 0 ] || [ "$rc" -eq 130 ] || fail "a learner exited with $rc on SIGINT: $(tail -n 3 "$dir"/l*.log)"
done
pids=()
echo "test_two_learners: passed"
