#!/usr/bin/env bash
# lfh-learner train --exploration-std: a run from an initial checkpoint takes the new noise (its
# checkpoints record it), a resumed run keeps it, and a resume asking for another noise is
# refused by name.
# Usage: test_exploration_cli.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
export OMP_NUM_THREADS=1
cfg="$src/launch_scripts/configs/local.yaml"  # log_std -1.2 (std 0.301), floor -3
common=(--config "$cfg" --domain 43 --experiment "exploration-test-$$")
"$bin/lfh-learner" "${common[@]}" init --scene-from "$src/tests/data/heldout_noisy_demos.mcap" --seed 2 \
  --out "$dir/init" 2> "$dir/init.log" || fail "init: $(tail -3 "$dir/init.log")"
train() { "$bin/lfh-learner" "${common[@]}" train --checkpoint-dir "$dir/ck" --metrics "$dir/m.jsonl" --steps 2 "$@"; }
# train_bg LOG ARGS...: the learner itself in the background (pid: its pid, so a signal reaches it).
train_bg() {
  local log="$1"
  shift
  "$bin/lfh-learner" "${common[@]}" train --checkpoint-dir "$dir/ck" --metrics "$dir/m.jsonl" --steps 2 "$@" 2> "$log" &
  pid=$!
  pids+=("$pid")
}

# Below the architecture's floor (exp(-3)): refused before anything is published.
train --init "$dir/init" --exploration-std 0.01 > /dev/null 2> "$dir/floor.log" && fail "a noise below the floor ran"
grep -q "exploration std 0.010000 is below the architecture's floor 0.049787" "$dir/floor.log" ||
  fail "unclear floor refusal: $(tail -3 "$dir/floor.log")"
[ ! -d "$dir/ck" ] || fail "the refused run left checkpoints"

# No actor publishes: the learner waits for groups, and checkpoints when interrupted.
train_bg "$dir/run.log" --init "$dir/init" --exploration-std 0.5
for _ in $(seq 100); do grep -q "waiting for" "$dir/run.log" && break; sleep 0.2; done
grep -q "exploration std 0.500 (the initial checkpoint's was 0.301)" "$dir/run.log" ||
  fail "no exploration line: $(cat "$dir/run.log")"
kill -INT "$pid"
wait "$pid" || fail "the interrupted learner failed: $(tail -3 "$dir/run.log")"
ls=$(jq -r .architecture "$dir"/ck/step_*/meta.json | jq .log_std)
awk -v l="$ls" 'BEGIN {exit !(l > -0.6932 && l < -0.6931)}' || fail "checkpoint log_std $ls, not log 0.5"

train --resume --exploration-std 0.3 > /dev/null 2> "$dir/refused.log" && fail "a resume with another noise ran"
grep -q "learner.exploration_std 0.300000 differs from the resumed checkpoint's 0.500000" "$dir/refused.log" ||
  fail "unclear refusal: $(tail -3 "$dir/refused.log")"
train_bg "$dir/resumed.log" --resume
for _ in $(seq 100); do grep -q "waiting for" "$dir/resumed.log" && break; sleep 0.2; done
grep -q "exploration std 0.500 (the resumed checkpoint's)" "$dir/resumed.log" || fail "resumed: $(cat "$dir/resumed.log")"
kill -INT "$pid"
wait "$pid" || true
echo "test_exploration_cli: passed"
