#!/usr/bin/env bash
# The README's main command end to end on a tiny config (tests/launch/tiny_local.yaml), from
# SFT (--set init=sft: the shipped base policy's network is too big for a test): every stage of
# run_local.sh's plan as lfh-experiment runs it — demonstrations, SFT, its evaluation, the
# default methods (GRPO and LfH) side by side over DDS while the initial policy is evaluated,
# frozen evaluations of every checkpoint, the report with the ratio's bootstrap — with the
# binaries of this build. Checks the run folder a user looks at, the terminal's progress (counts
# and step lines, no log flood), that nothing it started is left running, that a second run
# resumes instead of redoing, that runs side by side interrupted mid-training (a PPO one among
# them) resume, PPO with its value head, that a hung process is named, and that the old
# environment variables are refused rather than ignored.
# Usage: test_run_local.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$(cd "$1" && pwd)" src="$2"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }
tiny=(--runs "$dir/runs" --domain 57 --set init=sft --set demos.groups=12 --set eval_episodes=1 --set retention_episodes=1)
# (exec: in a background job the launcher itself is the job, so the test's signal reaches it;
# call it in a subshell otherwise.)
launch() { LFH_SKIP_INSTALL=1 LFH_BIN="$bin" exec "$src/launch_scripts/run_local.sh" "$@"; }
run() {
  (launch t "$src/tests/launch/tiny_local.yaml" "${tiny[@]}") > "$dir/out$1.txt" 2>&1 ||
    fail "run_local.sh (run $1) failed: $(tail -n 20 "$dir/out$1.txt")"
}
# A setting given the old way is refused, naming the new one, before anything is installed or run.
said="$(LFH_SEEDS="1 2" launch t "$src/tests/launch/tiny_local.yaml" "${tiny[@]}" 2>&1)" && fail "LFH_SEEDS was accepted"
[[ "$said" == *"LFH_SEEDS is no longer read"*"--set seeds=[1,2,3]"* ]] || fail "unclear refusal of LFH_SEEDS: '$said'"
[ ! -e "$dir/runs" ] || fail "a refused launch made a run folder"
said="$(launch t "$src/tests/launch/tiny_local.yaml" "${tiny[@]}" --set methods=[grpo,lfh-fast] 2>&1)" && fail "lfh-fast was accepted"
[[ "$said" == *"'fast' in method 'lfh-fast' is no option"* ]] || fail "unclear refusal of lfh-fast: '$said'"
[ ! -e "$dir/runs" ] || fail "a refused plan made a run folder"
run 1
out="$dir/out1.txt" rd="$dir/runs/t"

# The run folder: the SFT stage's, then the comparison's for the held-out suite.
sd="$rd/heldout_push" methods="grpo lfh-dec-fade"
for f in config.yaml demos.mcap sft/step_000000/meta.json eval/sft_train.json heldout_push/eval/init.json \
         heldout_push/eval/retain/init.json heldout_push/summary.md; do
  [ -s "$rd/$f" ] || fail "no $f in the run folder: $(ls -R "$rd" | head -40)"
done
for m in $methods; do
  [ "$(wc -l < "$sd/$m/seed1/metrics.jsonl")" -eq 2 ] || fail "$m: $(wc -l < "$sd/$m/seed1/metrics.jsonl") metrics lines, not 2"
  [ -f "$sd/$m/seed1/checkpoints/step_000002/meta.json" ] || fail "$m: no step-2 checkpoint"
  ls "$sd/$m/seed1/eval/step_"*.json > /dev/null 2>&1 || fail "$m: no frozen evaluation of its checkpoints"
  # The plan's retention suite beside every checkpoint's evaluation, and in the report.
  [ "$(ls "$sd/$m/seed1/eval/retain")" = "$(cd "$sd/$m/seed1/eval" && ls step_*.json)" ] ||
    fail "$m: retention evaluations $(ls "$sd/$m/seed1/eval/retain" | tr '\n' ' ') beside $(ls "$sd/$m/seed1/eval")"
  [ "$(jq -r .suite "$sd/$m/seed1/eval/retain/step_000002.json")" = retain ] || fail "$m: a retention evaluation not on 'retain'"
  # Evaluations start from initial states no run trains from (the plan's default eval_states).
  [ "$(jq -r .states "$sd/$m/seed1/eval/step_000002.json")" = held-out ] || fail "$m: an evaluation not from held-out states"
  grep -q "^| $m | 1 | .* |" <(sed -n '/^Retention on retain/,/^$/p;/^| method | seeds | final retention/,/^$/p' "$sd/summary.md") ||
    fail "$m: no retention row: $(cat "$sd/summary.md")"
  grep -q "^| $m |" "$sd/summary.md" || fail "summary.md has no $m row: $(cat "$sd/summary.md")"
  find "$sd/$m/seed1/videos" -name '*.mp4' -size +1k | grep -q . || fail "$m: no rollout video"
done
for png in success groups_kept success_se; do
  [ "$(head -c 4 "$sd/$png.png" 2>/dev/null | tail -c 3)" = PNG ] || fail "no $png.png"
done
# The ratio's uncertainty: with one seed, the bootstrap redraws the evaluations.
grep -q "redrawing every evaluation's per-task successes" "$sd/summary.md" || fail "no ratio bootstrap: $(cat "$sd/summary.md")"

# The terminal: each stage says what it does, a line per learner step (naming its run: two
# share the terminal), counts not log lines.
grep -q "demonstrations 12/12" "$out" || fail "no demonstration count: $(head -20 "$out")"
grep -q "2 run(s), 2 side by side" "$out" || fail "the runs were not side by side: $(head -30 "$out")"
for m in $methods; do
  grep -q "training heldout_push/$m/seed1 (partition t.heldout_push.$m.s1); progress:" "$out" || fail "no training line for $m"
  [ "$(grep -c "heldout_push/$m/seed1 step [12]/2 | rollouts " "$out")" -eq 2 ] || fail "$m progress lines: $(grep ' step ' "$out")"
done
! grep -q "\] group [0-9]" "$out" || fail "actor log lines reached the terminal: $(grep -m3 '] group' "$out")"
lines=$(wc -l < "$out")
[ "$lines" -lt 150 ] || fail "$lines terminal lines for a two-step job (a log flood)"
grep -q "lfh-experiment: done; see $sd/summary.md" "$out" || fail "no final line: $(tail -3 "$out")"
# Every run records the build that trained it (what lfh-compare pairs by), the one the runner said.
build=$(jq -r .build "$sd/grpo/seed1/build.json")
[[ "$build" =~ ^[0-9a-f]{16}$ ]] && [ "$(jq -r .build "$sd/lfh-dec-fade/seed1/build.json")" = "$build" ] ||
  fail "no build id in the runs: $(cat "$sd"/*/seed1/build.json)"
grep -q "lfh-experiment: build $build " "$out" || fail "the runner did not say its build $build: $(head -5 "$out")"

# Nothing it started outlives it.
! pgrep -f -- "$dir/runs" > /dev/null || fail "processes left running: $(pgrep -af -- "$dir/runs")"

# Again: everything is there, so nothing is recorded, cloned, trained or evaluated twice.
run 2
grep -q "recording\|behaviour cloning\|evaluating" "$dir/out2.txt" && fail "the second run redid work: $(cat "$dir/out2.txt")"
for m in $methods; do
  grep -q "heldout_push/$m/seed1 already has 2 steps" "$dir/out2.txt" || fail "the second run did not skip $m: $(cat "$dir/out2.txt")"
done
# Interrupted during training (SIGTERM to the launcher alone): every process of both runs side by
# side stops, the learners leave checkpoints, and the next run resumes them to the end with one
# metrics line per step. PPO among them: its value head goes through the checkpoint too.
sed 's/^  steps: 2/  steps: 6/' "$src/tests/launch/tiny_local.yaml" > "$dir/six.yaml"
launch u "$dir/six.yaml" "${tiny[@]}" --set methods=[ppo,grpo] > "$dir/out3.txt" 2>&1 &
launcher=$!
for _ in $(seq 600); do grep -q "ppo/seed1 step 2/6 " "$dir/out3.txt" && break; sleep 0.2; done
grep -q "ppo/seed1 step 2/6 " "$dir/out3.txt" || fail "no second step to interrupt after: $(tail -5 "$dir/out3.txt")"
kill -TERM "$launcher"
rc=0; wait "$launcher" || rc=$?
[ "$rc" -eq 130 ] || fail "interrupted launcher exited $rc: $(tail -5 "$dir/out3.txt")"
grep -q "interrupted, stopping every process" "$dir/out3.txt" || fail "no interruption message"
! pgrep -f -- "$dir/runs" > /dev/null || fail "processes left after the interrupt: $(pgrep -af -- "$dir/runs")"
ppo="$dir/runs/u/heldout_push/ppo/seed1"
ls "$ppo/checkpoints" | grep -q step_ || fail "no checkpoint after the interrupt"
ls "$ppo"/checkpoints/step_*/value.lfhw > /dev/null 2>&1 || fail "a PPO checkpoint without its value head"
had=$(wc -l < "$ppo/metrics.jsonl")
[ "$had" -ge 2 ] && [ "$had" -lt 6 ] || fail "$had steps when interrupted"
(launch u "$dir/six.yaml" "${tiny[@]}" --set methods=[ppo,grpo]) > "$dir/out4.txt" 2>&1 ||
  fail "the resumed run failed: $(tail -n 20 "$dir/out4.txt")"
grep -q "resumed" "$dir/out4.txt" || fail "the second run did not resume: $(grep -m5 'step\|train' "$dir/out4.txt")"
for m in ppo grpo; do
  [ "$(jq -s -c 'map(.step)' "$dir/runs/u/heldout_push/$m/seed1/metrics.jsonl")" = "[1,2,3,4,5,6]" ] ||
    fail "$m steps after the resume: $(jq -s -c 'map(.step)' "$dir/runs/u/heldout_push/$m/seed1/metrics.jsonl")"
done
[ "$(jq -s -c 'map(.algorithm == "ppo" and (.loss_value | type) == "number") | all' "$ppo/metrics.jsonl")" = true ] ||
  fail "PPO metrics without loss_value: $(head -c 400 "$ppo/metrics.jsonl")"

# A hung process (SIGSTOP: alive to kill -0, silent on the heartbeats) stops the run within
# the plan's supervision.stale_s, named, and the launcher leaves nothing behind (the stopped actor included).
launch u "$dir/six.yaml" "${tiny[@]}" --set methods=[lfh] --set supervision.stale_s=5 > "$dir/out5.txt" 2>&1 &
launcher=$!
for _ in $(seq 600); do grep -q " step 1/6 " "$dir/out5.txt" && break; sleep 0.2; done
grep -q " step 1/6 " "$dir/out5.txt" || fail "no first step before the hang: $(tail -5 "$dir/out5.txt")"
actor=$(pgrep -f -- "lfh-actor --config $dir/runs/u/heldout_push/lfh/seed1/config.yaml") ||
  fail "no actor of u/heldout_push/lfh/seed1 running"
kill -STOP $actor
t0=$SECONDS
rc=0; wait "$launcher" || rc=$?
[ "$rc" -ne 0 ] || fail "the launcher finished with a hung actor"
grep -q "stale: actor/0 (pid $actor" "$dir/out5.txt" || fail "the hung actor was not named: $(tail -5 "$dir/out5.txt")"
[ $((SECONDS - t0)) -lt 90 ] || fail "the hang took $((SECONDS - t0)) s to stop the run"
! pgrep -f -- "$dir/runs" > /dev/null || fail "processes left after the hang: $(pgrep -af -- "$dir/runs")"
echo "test_run_local: passed ($lines terminal lines; interrupted at step $had and resumed; a hung actor named)"
