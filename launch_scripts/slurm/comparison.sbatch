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
# kept). Submit from the checkout (or set LFH_SRC); binaries: LFH_BIN, else the checkout's build/bin.
#SBATCH --job-name=lfh-cmp
#SBATCH --signal=B:TERM@120
#SBATCH --output=lfh-cmp-%A_%a.out
#SBATCH --open-mode=append
set -euo pipefail
src="${LFH_SRC:-${SLURM_SUBMIT_DIR:-$(pwd)}}"
[ $# -ge 1 ] || { echo "usage: sbatch --array=0-N comparison.sbatch PLAN [lfh-experiment run options]" >&2; exit 2; }
i="${SLURM_ARRAY_TASK_ID:?comparison.sbatch runs as a job array (sbatch --array=0-N)}"
bin="${LFH_BIN:-$src/build/bin}"
cd "$src"
# exec: Slurm's SIGTERM (scancel, the time limit) reaches the runner, which stops its processes
# (the learner checkpoints first).
exec "$bin/lfh-experiment" run "$@" --run "$i" --no-report
