#!/usr/bin/env bash
# Every process that runs the network takes a device setting, and a GPU asked for that is not
# there (Debian's LibTorch has no CUDA; device 99 on a CUDA build) stops it at start, naming the
# setting, before it reads data or writes anything: lfh-learner train and sft (learner.device),
# lfh-actor and lfh-eval (actor.device). cpu, the default, runs.
# Usage: test_device.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
export LFH_TORCH_THREADS=1
common=(--config "$src/launch_scripts/configs/close_start.yaml" --domain 58 --experiment "device-$$")
demos="$src/tests/data/heldout_noisy_demos.mcap"
refused='is '"'"'cuda:99'"'"' but (this LibTorch sees no CUDA device|only [0-9]+ CUDA device)'

# refuses NAME SETTING CMD...: CMD fails within 60 s and its log names SETTING and why.
refuses() {
  local name="$1" setting="$2"
  shift 2
  local rc=0
  timeout 60 "$@" > "$dir/$name.log" 2>&1 || rc=$?
  [ "$rc" -ne 0 ] || fail "$name: $setting=cuda:99 did not stop it"
  [ "$rc" -ne 124 ] || fail "$name: $setting=cuda:99 hung instead of stopping at start"
  grep -Eq "$setting $refused" "$dir/$name.log" ||
    fail "$name stopped without saying why: $(tail -n 3 "$dir/$name.log")"
}

refuses train learner.device "$bin/lfh-learner" "${common[@]}" --set learner.device=cuda:99 train \
  --init "$src/data/base_policy" --checkpoint-dir "$dir/ck" --metrics "$dir/train/metrics.jsonl"
[ ! -e "$dir/train" ] && [ ! -e "$dir/ck" ] || fail "the refused learner wrote metrics or checkpoints"
refuses sft learner.device "$bin/lfh-learner" "${common[@]}" --set learner.device=cuda:99 sft --demos "$demos" \
  --out "$dir/sft"
[ ! -e "$dir/sft" ] || fail "the refused SFT wrote $dir/sft"
refuses actor actor.device "$bin/lfh-actor" "${common[@]}" --set actor.device=cuda:99 --checkpoint \
  "$src/data/base_policy" --groups 1
refuses eval actor.device "$bin/lfh-eval" "${common[@]}" --set actor.device=cuda:99 --checkpoint \
  "$src/data/base_policy" --suite close_start --episodes 1
grep -q "actor.device" "$dir/eval.log" || fail "lfh-eval's refusal does not name actor.device"

# The default device runs: an SFT of one epoch on three clean demonstrations and a one-episode
# evaluation, on the CPU.
"$bin/lfh-record" "${common[@]}" -o "$dir/demos.mcap" --topics TrajectoryGroup --count 3 2> "$dir/demos-rec.log" &
rec=$!
pids+=("$rec")
"$bin/lfh-actor" "${common[@]}" --demos --suite close_start --k 1 --groups 3 2> "$dir/demos-actor.log" ||
  fail "lfh-actor --demos: $(tail -n 2 "$dir/demos-actor.log")"
wait "$rec" || fail "lfh-record: $(tail -n 2 "$dir/demos-rec.log")"
"$bin/lfh-learner" "${common[@]}" --set learner.device=cpu --set learner.sft.epochs=1 sft --demos "$dir/demos.mcap" \
  --out "$dir/sft-cpu" > "$dir/sft-cpu.log" 2>&1 || fail "sft on cpu: $(tail -n 3 "$dir/sft-cpu.log")"
[ -f "$dir/sft-cpu/step_000000/meta.json" ] || fail "sft on cpu wrote no checkpoint: $(ls -R "$dir/sft-cpu")"
"$bin/lfh-eval" "${common[@]}" --set actor.device=cpu --checkpoint "$dir/sft-cpu" --suite close_start \
  --episodes 1 > "$dir/eval-cpu.log" 2>&1 || fail "eval on cpu: $(tail -n 3 "$dir/eval-cpu.log")"
grep -q "^success " "$dir/eval-cpu.log" || fail "eval on cpu printed no result: $(tail -n 3 "$dir/eval-cpu.log")"
echo "test_device: every process refused cuda:99 at start and ran on cpu"
