#!/usr/bin/env bash
# The main job on one machine: installs what is missing, builds, then runs the experiment's
# processes over DDS on loopback, each with its own log in runs/<experiment>/logs/.
#
# Today the foundation is all there is (the actor, learner and relabeler come with their own
# issues): the job starts the experiment's recorder, shows its heartbeat with lfh-status, stops
# it cleanly and checks the recording, so a fresh machine proves its whole DDS + MCAP path.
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
for b in lfh-actor lfh-relabeler lfh-learner; do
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

echo "run_local: experiment '$experiment' on DDS domain $domain, logs in $run_dir/logs"
"$bin/lfh-record" --experiment "$experiment" --domain "$domain" -o "$run_dir/topics.mcap" \
  --log-file "$run_dir/logs/record-0.log" 2>/dev/null &
pids+=($!)

# Wait for the recorder's heartbeat before going on, as the launcher does for every stage.
if ! "$bin/lfh-status" --experiment "$experiment" --domain "$domain" --wait 3 --log-level warn; then
  echo "run_local: no heartbeat from lfh-record (see $run_dir/logs/record-0.log)" >&2
  stop_all
  exit 1
fi
sleep 2
stop_all
trap - INT TERM

echo "run_local: recording closed: $(stat -c %s "$run_dir/topics.mcap") bytes in $run_dir/topics.mcap"
if [ "${#missing[@]}" -gt 0 ]; then
  cat <<MSG
run_local: the training processes are not built yet (${missing[*]}): this checkout has the
foundation only (topics, transport, record/replay, status, transport benchmark). The LfH job
(SFT, then GRPO and LfH on the held-out suite) runs here once they land.
MSG
fi
