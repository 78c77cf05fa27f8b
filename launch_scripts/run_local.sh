#!/usr/bin/env bash
# The main job on one machine: installs what is missing, builds, then runs the experiment's
# processes over DDS on loopback, each with its own log in runs/<experiment>/logs/.
#
# What runs today (the learner and the relabeler come with their own issues): the experiment's
# recorder, then the actor's scripted experts on the training suite, recorded as the SFT
# demonstrations (runs/<experiment>/demos.mcap) with a captioned video per group; lfh-status
# shows the heartbeats; everything stops cleanly.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
experiment="${1:-local}"
domain="${LFH_DOMAIN:-0}"

launch_scripts/install_deps.sh
launch_scripts/build.sh

run_dir="runs/$experiment"
mkdir -p "$run_dir/logs"
bin=build/bin

missing=()
for b in lfh-relabeler lfh-learner; do
  [ -x "$bin/$b" ] || missing+=("$b")
done

# Threads: three libtorch processes and llvmpipe must not oversubscribe two cores.
export OMP_NUM_THREADS=1 LP_NUM_THREADS=1

pids=()
stop_all() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap 'echo "run_local: interrupted, stopping"; stop_all; exit 130' INT TERM

groups="${LFH_DEMO_GROUPS:-4}"
k="${LFH_DEMO_K:-2}"
echo "run_local: experiment '$experiment' on DDS domain $domain, logs in $run_dir/logs"
"$bin/lfh-record" --experiment "$experiment" --domain "$domain" -o "$run_dir/demos.mcap" \
  --topics TrajectoryGroup --count "$groups" --log-file "$run_dir/logs/record-0.log" 2>/dev/null &
pids+=($!)

# Wait for the recorder's heartbeat before going on, as the launcher does for every stage.
if ! "$bin/lfh-status" --experiment "$experiment" --domain "$domain" --wait 3 --log-level warn; then
  echo "run_local: no heartbeat from lfh-record (see $run_dir/logs/record-0.log)" >&2
  stop_all
  exit 1
fi

echo "run_local: $groups demonstration groups of K=$k from the scripted experts"
if ! "$bin/lfh-actor" --experiment "$experiment" --domain "$domain" --demos --groups "$groups" --k "$k" \
     --video-every 1 --video-dir "$run_dir/videos" --log-file "$run_dir/logs/actor-0.log"; then
  echo "run_local: lfh-actor failed (see $run_dir/logs/actor-0.log)" >&2
  stop_all
  exit 1
fi
for p in "${pids[@]}"; do wait "$p" || { echo "run_local: lfh-record exited with $?" >&2; exit 1; }; done
pids=()
trap - INT TERM

echo "run_local: $(stat -c %s "$run_dir/demos.mcap") bytes of demonstrations in $run_dir/demos.mcap"
echo "run_local: videos in $run_dir/videos: $(ls "$run_dir/videos" | tr '\n' ' ')"
if [ "${#missing[@]}" -gt 0 ]; then
  cat <<MSG
run_local: the training processes are not built yet (${missing[*]}): this checkout has the
foundation and the simulated actor. The LfH job (SFT on these demonstrations, then GRPO and
LfH on the held-out suite) runs here once they land.
MSG
fi
