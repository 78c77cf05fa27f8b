#!/usr/bin/env bash
# The main job on one machine: installs what is missing, builds, then
#   1. records scripted demonstrations on the training suite (cached),
#   2. behaviour-clones them into the SFT checkpoint (cached),
#   3. trains GRPO and then LfH from that checkpoint on the held-out task suite, same seed and
#      rollout budget, each in its own DDS partition <experiment>.<method>, with the learner,
#      the relabeler (oracle backend, LfH only) and the actor as separate processes,
#   4. evaluates the initial and the saved checkpoints with frozen-policy rollouts,
#   5. writes plots, videos and a summary table (launch_scripts/report.sh).
# Everything lands in runs/<experiment>/. Ctrl-C stops every process cleanly (the learner
# checkpoints); running the script again resumes where it stopped.
#
# Usage: launch_scripts/run_local.sh [experiment] [config]
#   LFH_DOMAIN (0), LFH_DEMO_GROUPS (300), LFH_EVAL_EPISODES (8 per task), LFH_METHODS ("grpo lfh"),
#   LFH_SKIP_INSTALL=1 to skip install_deps.sh.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
experiment="${1:-local}"
config="${2:-launch_scripts/configs/local.yaml}"
domain="${LFH_DOMAIN:-0}"
demo_groups="${LFH_DEMO_GROUPS:-300}"
eval_episodes="${LFH_EVAL_EPISODES:-8}"
methods="${LFH_METHODS:-grpo lfh}"

[ "${LFH_SKIP_INSTALL:-0}" = 1 ] || launch_scripts/install_deps.sh
launch_scripts/build.sh

run_dir="runs/$experiment"
mkdir -p "$run_dir/logs" "$run_dir/eval"
cp "$config" "$run_dir/config.yaml"
bin=build/bin
common=(--config "$config" --domain "$domain")

# Threads: three libtorch processes and llvmpipe must not oversubscribe two cores.
export OMP_NUM_THREADS=1 LP_NUM_THREADS=1

pids=()
names=()
learner_pid=""
stop_all() {
  # The learner first: it checkpoints and publishes its last weights while the others still run.
  if [ -n "$learner_pid" ]; then kill -INT "$learner_pid" 2>/dev/null || true; wait "$learner_pid" 2>/dev/null || true; fi
  learner_pid=""
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=()
  names=()
}
trap 'echo "run_local: interrupted, stopping every process (the learner checkpoints)"; stop_all; exit 130' INT TERM

# start NAME LOG CMD...: runs CMD in the background, remembered for stop_all.
start() {
  local name="$1" log="$2"
  shift 2
  "$@" --log-file "$log" 2>>"$log.stderr" &
  pids+=($!)
  names+=("$name")
}

# Stops everything if one of the started processes died (naming it and its exit code).
check_alive() {
  for i in "${!pids[@]}"; do
    if ! kill -0 "${pids[$i]}" 2>/dev/null; then
      local rc=0
      wait "${pids[$i]}" || rc=$?
      echo "run_local: ${names[$i]} exited with code $rc (see $run_dir/logs/)" >&2
      stop_all
      exit 1
    fi
  done
}

# ---------------------------------------------------------------- 1. demonstrations
if [ ! -s "$run_dir/demos.mcap" ]; then
  echo "run_local: recording $demo_groups scripted demonstrations on the training suite"
  start record "$run_dir/logs/record.log" "$bin/lfh-record" "${common[@]}" --experiment "$experiment.demos" \
    -o "$run_dir/demos.mcap.part" --topics TrajectoryGroup --count "$demo_groups"
  "$bin/lfh-actor" "${common[@]}" --experiment "$experiment.demos" --demos --suite train --k 1 \
    --groups "$demo_groups" --seed 7 --video-every 100 --video-dir "$run_dir/videos/demos" \
    --log-file "$run_dir/logs/demos-actor.log"
  wait "${pids[0]}"
  pids=()
  names=()
  mv "$run_dir/demos.mcap.part" "$run_dir/demos.mcap"
fi

# ---------------------------------------------------------------- 2. SFT
sft="$run_dir/sft"
if [ ! -f "$sft/step_000000/meta.json" ]; then
  echo "run_local: behaviour cloning (progress in $run_dir/logs/sft.log)"
  LFH_TORCH_THREADS=2 "$bin/lfh-learner" "${common[@]}" --experiment "$experiment" sft --demos "$run_dir/demos.mcap" \
    --out "$sft" --log-file "$run_dir/logs/sft.log"
fi
for suite in train heldout_task; do
  if [ ! -s "$run_dir/eval/sft_$suite.json" ]; then
    echo "run_local: evaluating the SFT policy on '$suite' ($eval_episodes episodes per task)"
    "$bin/lfh-eval" --checkpoint "$sft" --suite "$suite" --episodes "$eval_episodes" \
      --out "$run_dir/eval/sft_$suite.json" --video-dir "$run_dir/videos/sft_$suite" \
      --log-file "$run_dir/logs/eval-sft-$suite.log" | sed 's/^/run_local:   /'
  fi
done

# ---------------------------------------------------------------- 3. RL, one method at a time
steps=$(sed -n 's/^  steps: *\([0-9]*\).*/\1/p' "$config" | head -1)
for method in $methods; do
  mdir="$run_dir/$method"
  mkdir -p "$mdir"
  part="$experiment.$method"
  done_steps=0
  [ -s "$mdir/metrics.jsonl" ] && done_steps=$(wc -l < "$mdir/metrics.jsonl")
  if [ "$done_steps" -ge "${steps:-0}" ] && [ "${steps:-0}" -gt 0 ]; then
    echo "run_local: $method already has $done_steps steps"
    continue
  fi
  resume=()
  [ -d "$mdir/checkpoints" ] && ls "$mdir/checkpoints" | grep -q step_ && resume=(--resume)
  echo "run_local: training $method on the held-out suite (partition $part); progress:"
  algo=lfh
  [ "$method" = grpo ] && algo=grpo
  if [ "$algo" = lfh ]; then
    start relabeler "$run_dir/logs/$method-relabeler.log" "$bin/lfh-relabeler" "${common[@]}" --experiment "$part" \
      --video-every 10 --video-dir "$mdir/hindsight_videos"
  fi
  start actor "$run_dir/logs/$method-actor.log" "$bin/lfh-actor" "${common[@]}" --experiment "$part" \
    --video-every 10 --video-dir "$mdir/videos"
  llog="$run_dir/logs/$method-learner.log"
  : > "$llog"
  LFH_TORCH_THREADS=2 "$bin/lfh-learner" "${common[@]}" --experiment "$part" train --algorithm "$algo" \
    --init "$sft" --checkpoint-dir "$mdir/checkpoints" --metrics "$mdir/metrics.jsonl" "${resume[@]}" \
    --log-file "$llog" 2>>"$llog.stderr" &
  learner_pid=$!
  tail -n 0 -F "$llog" 2>/dev/null | grep --line-buffered -E " step [0-9]+/| auto cap| resumed " | sed -u 's/^.*\] /run_local:   /' &
  progress_pid=$!
  while kill -0 "$learner_pid" 2>/dev/null; do
    check_alive
    sleep 2
  done
  rc=0
  wait "$learner_pid" || rc=$?
  learner_pid=""
  kill "$progress_pid" 2>/dev/null || true
  if [ "$rc" -ne 0 ]; then
    echo "run_local: lfh-learner ($method) exited with code $rc:" >&2
    tail -n 5 "$llog.stderr" >&2
    stop_all
    exit 1
  fi
  stop_all
done

# ---------------------------------------------------------------- 4. frozen evaluations
for method in $methods; do
  for ck in "$run_dir/$method"/checkpoints/step_*; do
    [ -f "$ck/meta.json" ] || continue
    out="$run_dir/eval/${method}_$(basename "$ck").json"
    [ -s "$out" ] && continue
    echo "run_local: evaluating $method $(basename "$ck")"
    "$bin/lfh-eval" --checkpoint "$ck" --suite heldout_task --episodes "$eval_episodes" --out "$out" \
      --log-file "$run_dir/logs/eval-$method.log" | sed 's/^/run_local:   /'
  done
done

# ---------------------------------------------------------------- 5. report
launch_scripts/report.sh "$run_dir" $methods
echo "run_local: done; see $run_dir/summary.md"
