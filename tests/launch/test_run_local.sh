#!/usr/bin/env bash
# The README's main command end to end on a tiny config (tests/launch/tiny_local.yaml): every
# stage of run_local.sh — demonstrations, SFT, its evaluations, GRPO and LfH over DDS, frozen
# evaluations of every checkpoint, the report — with the binaries of this build. Checks the
# run folder a user looks at, the terminal's progress (counts and step lines, no log flood),
# that nothing it started is left running, that a second run resumes instead of redoing, and that
# a PPO run interrupted mid-training resumes with its value head.
# Usage: test_run_local.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$(cd "$1" && pwd)" src="$2"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }
run() {
  LFH_SKIP_INSTALL=1 LFH_BIN="$bin" LFH_RUNS="$dir/runs" LFH_DOMAIN=57 LFH_DEMO_GROUPS=12 LFH_EVAL_EPISODES=1 \
    "$src/launch_scripts/run_local.sh" t "$src/tests/launch/tiny_local.yaml" > "$dir/out$1.txt" 2>&1 ||
    fail "run_local.sh (run $1) failed: $(tail -n 20 "$dir/out$1.txt")"
}
run 1
out="$dir/out1.txt" rd="$dir/runs/t"

# The run folder.
for f in config.yaml demos.mcap sft/step_000000/meta.json eval/sft_train.json eval/sft_heldout_push.json summary.md; do
  [ -s "$rd/$f" ] || fail "no $f in the run folder: $(ls -R "$rd" | head -40)"
done
for m in grpo lfh; do
  [ "$(wc -l < "$rd/$m/metrics.jsonl")" -eq 2 ] || fail "$m: $(wc -l < "$rd/$m/metrics.jsonl") metrics lines, not 2"
  [ -f "$rd/$m/checkpoints/step_000002/meta.json" ] || fail "$m: no step-2 checkpoint"
  ls "$rd/eval/${m}_step_"*.json > /dev/null 2>&1 || fail "$m: no frozen evaluation of its checkpoints"
  grep -q "^| $m |" "$rd/summary.md" || fail "summary.md has no $m row: $(cat "$rd/summary.md")"
done
for png in success groups_kept train_success; do
  [ "$(head -c 4 "$rd/$png.png" 2>/dev/null | tail -c 3)" = PNG ] || fail "no $png.png"
done
find "$rd/videos" -name '*.mp4' -size +1k | grep -q . || fail "no rollout video"

# The terminal: each stage says what it does, a line per learner step, counts not log lines.
grep -q "demonstrations 12/12" "$out" || fail "no demonstration count: $(head -20 "$out")"
for m in grpo lfh; do
  grep -q "training $m (partition t.$m); progress:" "$out" || fail "no training line for $m"
done
[ "$(grep -c ' step [12]/2 | rollouts ' "$out")" -eq 4 ] || fail "progress lines: $(grep ' step ' "$out")"
! grep -q "\] group [0-9]" "$out" || fail "actor log lines reached the terminal: $(grep -m3 '] group' "$out")"
lines=$(wc -l < "$out")
[ "$lines" -lt 150 ] || fail "$lines terminal lines for a two-step job (a log flood)"
grep -q "run_local: done; see $rd/summary.md" "$out" || fail "no final line: $(tail -3 "$out")"

# Nothing it started outlives it.
! pgrep -f -- "--domain 57" > /dev/null || fail "processes left running: $(pgrep -af -- '--domain 57')"

# Again: everything is there, so nothing is recorded, cloned, trained or evaluated twice.
run 2
grep -q "recording\|behaviour cloning\|evaluating" "$dir/out2.txt" && fail "the second run redid work: $(cat "$dir/out2.txt")"
for m in grpo lfh; do
  grep -q "$m already has 2 steps" "$dir/out2.txt" || fail "the second run did not skip $m: $(cat "$dir/out2.txt")"
done
# Interrupted during training (SIGTERM, as Ctrl-C reaches a foreground job as SIGINT): every
# process stops, the learner leaves a checkpoint, and the next run resumes from it to the end
# with one metrics line per step. PPO here: its value head goes through the checkpoint too.
sed 's/^  steps: 2/  steps: 6/' "$src/tests/launch/tiny_local.yaml" > "$dir/six.yaml"
LFH_SKIP_INSTALL=1 LFH_BIN="$bin" LFH_RUNS="$dir/runs" LFH_DOMAIN=57 LFH_DEMO_GROUPS=12 LFH_EVAL_EPISODES=1 \
  LFH_METHODS=ppo "$src/launch_scripts/run_local.sh" u "$dir/six.yaml" > "$dir/out3.txt" 2>&1 &
launcher=$!
for _ in $(seq 600); do grep -q " step 2/6 " "$dir/out3.txt" && break; sleep 0.2; done
grep -q " step 2/6 " "$dir/out3.txt" || fail "no second step to interrupt after: $(tail -5 "$dir/out3.txt")"
kill -TERM "$launcher"
rc=0; wait "$launcher" || rc=$?
[ "$rc" -eq 130 ] || fail "interrupted launcher exited $rc: $(tail -5 "$dir/out3.txt")"
grep -q "interrupted, stopping every process" "$dir/out3.txt" || fail "no interruption message"
! pgrep -f -- "--domain 57" > /dev/null || fail "processes left after the interrupt: $(pgrep -af -- '--domain 57')"
ls "$dir/runs/u/ppo/checkpoints" | grep -q step_ || fail "no checkpoint after the interrupt"
ls "$dir"/runs/u/ppo/checkpoints/step_*/value.lfhw > /dev/null 2>&1 || fail "a PPO checkpoint without its value head"
had=$(wc -l < "$dir/runs/u/ppo/metrics.jsonl")
[ "$had" -ge 2 ] && [ "$had" -lt 6 ] || fail "$had steps when interrupted"
LFH_SKIP_INSTALL=1 LFH_BIN="$bin" LFH_RUNS="$dir/runs" LFH_DOMAIN=57 LFH_DEMO_GROUPS=12 LFH_EVAL_EPISODES=1 \
  LFH_METHODS=ppo "$src/launch_scripts/run_local.sh" u "$dir/six.yaml" > "$dir/out4.txt" 2>&1 ||
  fail "the resumed run failed: $(tail -n 20 "$dir/out4.txt")"
grep -q "resumed" "$dir/out4.txt" || fail "the second run did not resume: $(grep -m5 'step\|train' "$dir/out4.txt")"
[ "$(jq -s -c 'map(.step)' "$dir/runs/u/ppo/metrics.jsonl")" = "[1,2,3,4,5,6]" ] ||
  fail "steps after the resume: $(jq -s -c 'map(.step)' "$dir/runs/u/ppo/metrics.jsonl")"
[ "$(jq -s -c 'map(.algorithm == "ppo" and (.loss_value | type) == "number") | all' "$dir/runs/u/ppo/metrics.jsonl")" = true ] ||
  fail "PPO metrics without loss_value: $(head -c 400 "$dir/runs/u/ppo/metrics.jsonl")"

# A hung process (SIGSTOP: alive to kill -0, silent on the heartbeats) stops the run within
# LFH_STALE_S, named, and the launcher leaves nothing behind (the stopped actor included).
LFH_SKIP_INSTALL=1 LFH_BIN="$bin" LFH_RUNS="$dir/runs" LFH_DOMAIN=57 LFH_DEMO_GROUPS=12 LFH_EVAL_EPISODES=1 \
  LFH_STALE_S=5 LFH_METHODS=lfh "$src/launch_scripts/run_local.sh" u "$dir/six.yaml" > "$dir/out5.txt" 2>&1 &
launcher=$!
for _ in $(seq 600); do grep -q " step 1/6 " "$dir/out5.txt" && break; sleep 0.2; done
grep -q " step 1/6 " "$dir/out5.txt" || fail "no first step before the hang: $(tail -5 "$dir/out5.txt")"
actor=$(pgrep -f -- "lfh-actor .*--experiment u.lfh ") || fail "no actor of u.lfh running"
kill -STOP $actor
t0=$SECONDS
rc=0; wait "$launcher" || rc=$?
[ "$rc" -ne 0 ] || fail "the launcher finished with a hung actor"
grep -q "stale: actor/0 (pid $actor" "$dir/out5.txt" || fail "the hung actor was not named: $(tail -5 "$dir/out5.txt")"
[ $((SECONDS - t0)) -lt 90 ] || fail "the hang took $((SECONDS - t0)) s to stop the run"
! pgrep -f -- "--domain 57" > /dev/null || fail "processes left after the hang: $(pgrep -af -- '--domain 57')"
echo "test_run_local: passed ($lines terminal lines; interrupted at step $had and resumed; a hung actor named)"
