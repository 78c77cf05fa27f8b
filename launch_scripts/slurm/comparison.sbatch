#!/usr/bin/env bash
# A plan's runs as a Slurm job array: array task i is run i of `lfh-experiment runs PLAN`
# (trained on its node, then every checkpoint evaluated, in the plan's layout under
# RUNS/EXPERIMENT/SUITE/METHOD/seedN); the report afterwards, from any node:
# `lfh-experiment run PLAN [same options]` finds every run done and writes it.
#
#   n=$(build/bin/lfh-experiment runs PLAN [options] | wc -l)
#   sbatch --array=0-$((n - 1)) launch_scripts/slurm/comparison.sbatch PLAN [lfh-experiment run options]
#
# Every task resumes on resubmission (a finished run exits at once; evaluations that exist are
# kept). Three minutes before the time limit Slurm sends SIGUSR1: the runner stops its processes
# (the learner checkpoints first) and the task requeues itself, at most LFH_REQUEUE_MAX (20)
# times; scancel (SIGTERM) stops it the same way without a requeue. Submit from the checkout (or
# set LFH_SRC); binaries: LFH_BIN, else the checkout's build/bin.
#SBATCH --job-name=lfh-cmp
#SBATCH --signal=B:USR1@180
#SBATCH --requeue
#SBATCH --output=lfh-cmp-%A_%a.out
#SBATCH --open-mode=append
set -euo pipefail
src="${LFH_SRC:-${SLURM_SUBMIT_DIR:-$(pwd)}}"
[ $# -ge 1 ] || { echo "usage: sbatch --array=0-N comparison.sbatch PLAN [lfh-experiment run options]" >&2; exit 2; }
i="${SLURM_ARRAY_TASK_ID:?comparison.sbatch runs as a job array (sbatch --array=0-N)}"
bin="${LFH_BIN:-$src/build/bin}"
cd "$src"
# The runner in the background, so that this shell can take the time limit's signal: SIGTERM to
# the runner (which stops its processes, the learners first), then a requeue.
"$bin/lfh-experiment" run "$@" --run "$i" --no-report &
runner=$!
stop_runner() {
  trap - TERM INT USR1
  kill -TERM "$runner" 2> /dev/null || true
  wait "$runner" 2> /dev/null || true
}
on_time_limit() {
  stop_runner
  if [ "${SLURM_RESTART_COUNT:-0}" -lt "${LFH_REQUEUE_MAX:-20}" ]; then
    echo "comparison.sbatch: stopped before the time limit: requeued (restart $((${SLURM_RESTART_COUNT:-0} + 1))), it resumes by itself"
    scontrol requeue "${SLURM_JOB_ID:?}"
    exit 0
  fi
  echo "comparison.sbatch: stopped before the time limit after ${SLURM_RESTART_COUNT:-0} requeues: not requeued again" >&2
  exit 3
}
trap on_time_limit USR1
trap 'stop_runner; exit 143' TERM INT
rc=0
wait "$runner" || rc=$?
exit "$rc"
