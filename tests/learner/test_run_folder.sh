#!/usr/bin/env bash
# A run folder belongs to one run: lfh-learner train --init into a folder that holds a run is
# refused (naming --resume and --force-new) and leaves it as it was; --force-new moves the old
# run aside whole (checkpoints and metrics) before it starts, and the new run has its own run id.
# Usage: test_run_folder.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
export OMP_NUM_THREADS=1 LFH_TORCH_THREADS=1
common=(--config "$src/launch_scripts/configs/local.yaml" --domain 44 --experiment "run-folder-$$")
train=("$bin/lfh-learner" "${common[@]}" train --init "$src/data/base_policy" --checkpoint-dir "$dir/ck"
  --metrics "$dir/m.jsonl" --steps 2)
# run LOG ARGS...: a learner that waits for groups (no actor publishes), stopped once it waits;
# an interrupted learner checkpoints.
run() {
  local log="$1"
  shift
  "${train[@]}" "$@" 2> "$log" &
  local pid=$!
  pids+=($pid)
  for _ in $(seq 300); do grep -q "waiting for" "$log" && break; kill -0 "$pid" 2> /dev/null || break; sleep 0.2; done
  grep -q "waiting for" "$log" || fail "the learner did not start: $(tail -3 "$log")"
  kill -INT "$pid"
  wait "$pid" || fail "the interrupted learner failed: $(tail -3 "$log")"
}
run_id() { jq -r .run_id "$1"/step_*/meta.json; }

run "$dir/first.log"
first=$(run_id "$dir/ck")
[ -n "$first" ] && [ "$first" != null ] || fail "the checkpoint has no run id"
echo '{"run_id": "'"$first"'", "step": 1}' > "$dir/m.jsonl"  # as a step of that run would have written
before=$(cd "$dir" && find ck m.jsonl -type f | sort | xargs md5sum)

"${train[@]}" > /dev/null 2> "$dir/refused.log" && fail "a fresh start over a run was taken"
grep -q "already hold(s) a training run; --resume continues it, --force-new moves it aside" "$dir/refused.log" ||
  fail "unclear refusal: $(tail -3 "$dir/refused.log")"
[ "$(cd "$dir" && find ck m.jsonl -type f | sort | xargs md5sum)" = "$before" ] || fail "the refused start changed the run"

run "$dir/new.log" --force-new
aside=$(ls -d "$dir"/ck.previous-* 2> /dev/null | head -n 1)
[ -n "$aside" ] || fail "--force-new left no ck.previous-*: $(ls "$dir")"
[ "$(run_id "$aside")" = "$first" ] || fail "the moved checkpoints are not the first run's"
ls "$dir"/m.jsonl.previous-* > /dev/null 2>&1 || fail "--force-new did not move the metrics aside"
[ ! -s "$dir/m.jsonl" ] || fail "the new run's metrics hold the old run's lines: $(cat "$dir/m.jsonl")"
second=$(run_id "$dir/ck")
[ -n "$second" ] && [ "$second" != "$first" ] || fail "the new run has the old run id ($second)"
grep -q "the earlier run's .*/ck moved to" "$dir/new.log" || fail "--force-new did not say what it moved"
# A resume under settings that change the update is refused, every learner setting included
# (hindsight_fade was once left out of the hash); one that does not (keep_checkpoints) is taken.
resume_with() {
  "$bin/lfh-learner" "${common[@]}" --set "$1" train --init "$src/data/base_policy" --checkpoint-dir "$dir/ck" \
    --metrics "$dir/m.jsonl" --steps 2 --resume
}
resume_with learner.hindsight_fade=true > /dev/null 2> "$dir/fade.log" && fail "a resume with hindsight_fade flipped ran"
grep -q "written with learner config .*, this run has" "$dir/fade.log" || fail "unclear refusal: $(tail -3 "$dir/fade.log")"
"$bin/lfh-learner" "${common[@]}" --set learner.keep_checkpoints=3 train --init "$src/data/base_policy" \
  --checkpoint-dir "$dir/ck" --metrics "$dir/m.jsonl" --steps 2 --resume 2> "$dir/keep.log" &
pid=$!
pids+=($pid)
for _ in $(seq 300); do grep -q "waiting for" "$dir/keep.log" && break; kill -0 "$pid" 2> /dev/null || break; sleep 0.2; done
grep -q "resumed from" "$dir/keep.log" || fail "a resume with only keep_checkpoints changed was refused: $(tail -3 "$dir/keep.log")"
kill -INT "$pid"
wait "$pid" || true

# A full disk at checkpoint time: the error names the file and the reason, and no half
# checkpoint is left (a 200 KiB tmpfs in a mount namespace of the learner's own; root only).
if [ "$(id -u)" = 0 ] && command -v unshare > /dev/null; then
  mkdir -p "$dir/full"
  unshare -m sh -c 'mount -t tmpfs -o size=200k tmpfs "$1" && shift && exec "$@"' sh "$dir/full" \
    "$bin/lfh-learner" "${common[@]}" train --init "$src/data/base_policy" --checkpoint-dir "$dir/full/ck" \
    --metrics "$dir/full-m.jsonl" --steps 2 2> "$dir/full.log" &
  pid=$!
  pids+=($pid)
  for _ in $(seq 300); do grep -q "waiting for" "$dir/full.log" && break; kill -0 "$pid" 2> /dev/null || break; sleep 0.2; done
  grep -q "waiting for" "$dir/full.log" || fail "the learner on a small disk did not start: $(tail -3 "$dir/full.log")"
  kill -INT "$pid"
  rc=0
  wait "$pid" || rc=$?
  [ "$rc" != 0 ] || fail "a checkpoint that did not fit the disk was taken for written"
  grep -q "cannot write $dir/full/ck/.*: No space left on device" "$dir/full.log" ||
    fail "the full disk is not named with the file: $(tail -3 "$dir/full.log")"
else
  echo "test_run_folder: not root: the full-disk check is skipped"
fi
echo "test_run_folder: passed"
