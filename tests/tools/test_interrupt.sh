#!/usr/bin/env bash
# A signal before a process has done what its command line asked for is not a finished job:
# lfh-record before --count, lfh-actor before --groups and lfh-learner sft before its last
# epoch stop cleanly but exit 130, so that a launcher never takes half a demonstration file or
# half a behaviour cloning for the whole (the SFT writes no checkpoint at all). And a command
# that cannot do its job says so before it starts: K = 1 for training, a recording with nothing
# to report; a metrics path without a directory part is fine.
# Usage: test_interrupt.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
export OMP_NUM_THREADS=1 LP_NUM_THREADS=1 LFH_TORCH_THREADS=1
common=(--config "$src/launch_scripts/configs/close_start.yaml" --domain 47 --experiment "interrupt-$$")

# wait_for LOG TEXT: until LOG has TEXT (20 s at most).
wait_for() {
  for _ in $(seq 200); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done
  fail "no '$2' in $1: $(tail -3 "$1")"
}
# interrupt PID: SIGTERM to PID; its exit code in rc.
interrupt() {
  kill -TERM "$1"
  rc=0
  wait "$1" || rc=$?
}

# Done as asked: exit 0 (and three demonstrations for the SFT below).
"$bin/lfh-record" "${common[@]}" -o "$dir/demos.mcap" --topics TrajectoryGroup --count 3 2> "$dir/demos-rec.log" &
rec=$!
"$bin/lfh-actor" "${common[@]}" --demos --suite close_start --k 1 --groups 3 2> "$dir/demos-actor.log" ||
  fail "lfh-actor --groups 3: $(tail -2 "$dir/demos-actor.log")"
wait "$rec" || fail "lfh-record --count 3: $(tail -2 "$dir/demos-rec.log")"

"$bin/lfh-record" "${common[@]}" -o "$dir/rec.mcap" --topics TrajectoryGroup --count 1000 2> "$dir/rec.log" &
pids+=($!)
wait_for "$dir/rec.log" "recording experiment"
interrupt "${pids[-1]}"
[ "$rc" = 130 ] || fail "lfh-record interrupted before --count exited $rc"
grep -q "interrupted after 0 of the 1000 messages" "$dir/rec.log" || fail "lfh-record: $(tail -2 "$dir/rec.log")"
[ -s "$dir/rec.mcap" ] || fail "lfh-record left no file"

"$bin/lfh-actor" "${common[@]}" --demos --suite close_start --k 1 --groups 1000 --wait-readers 0 2> "$dir/actor.log" &
pids+=($!)
wait_for "$dir/actor.log" "] group 0 "
interrupt "${pids[-1]}"
[ "$rc" = 130 ] || fail "lfh-actor interrupted before --groups exited $rc"
grep -q "of the 1000 groups asked for" "$dir/actor.log" || fail "lfh-actor: $(tail -2 "$dir/actor.log")"

"$bin/lfh-learner" "${common[@]}" --set learner.sft.epochs=1 sft --demos "$dir/demos.mcap" --out "$dir/sft1" 2> "$dir/sft1.log" ||
  fail "a one-epoch SFT: $(tail -2 "$dir/sft1.log")"
[ -f "$dir/sft1/step_000000/meta.json" ] || fail "a finished SFT wrote no checkpoint"
"$bin/lfh-learner" "${common[@]}" --set learner.sft.epochs=1000 sft --demos "$dir/demos.mcap" --out "$dir/sft" 2> "$dir/sft.log" &
pids+=($!)
wait_for "$dir/sft.log" "sft epoch 1/1000"
interrupt "${pids[-1]}"
[ "$rc" = 130 ] || fail "lfh-learner sft interrupted exited $rc"
grep -q "interrupted after [0-9]* of 1000 epochs; no checkpoint written" "$dir/sft.log" || fail "sft: $(tail -2 "$dir/sft.log")"
[ ! -e "$dir/sft/step_000000" ] || fail "an interrupted SFT wrote a checkpoint"
# Refused before anything runs, by name.
said=$("$bin/lfh-actor" "${common[@]}" --k 1 2>&1) && fail "lfh-actor trained with K = 1"
[[ "$said" == *"actor.k is 1: a training group needs K >= 2"* ]] || fail "unclear K = 1 refusal: $said"
"$bin/lfh-record" "${common[@]}" -o "$dir/nothing.mcap" --duration 0.5 2> /dev/null || true
said=$("$bin/lfh-learner" "${common[@]}" loss --batch "$dir/nothing.mcap" --checkpoint "$dir/sft1" 2>&1) &&
  fail "lfh-learner loss reported on an empty recording"
[[ "$said" == *"nothing.mcap: no TRAIN TrajectoryGroups"* ]] || fail "unclear empty loss report: $said"
said=$("$bin/lfh-relabeler" "${common[@]}" evaluate --recording "$dir/nothing.mcap" 2>&1) &&
  fail "lfh-relabeler evaluate reported on an empty recording"
[[ "$said" == *"nothing.mcap: no TrajectoryGroups"* ]] || fail "unclear empty evaluate: $said"

# --metrics with no directory part: the learner starts (it once failed creating "").
(cd "$dir" && exec "$bin/lfh-learner" "${common[@]}" train --init "$dir/sft1" --metrics m.jsonl 2> "$dir/m.log") &
pids+=($!)
wait_for "$dir/m.log" "published policy version 0"
interrupt "${pids[-1]}"
[ "$rc" = 0 ] || fail "the learner with --metrics m.jsonl exited $rc: $(tail -3 "$dir/m.log")"
echo "test_interrupt: passed"
