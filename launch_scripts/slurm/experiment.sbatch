#!/usr/bin/env bash
# One lfh training run on a Slurm allocation: the learner and the relabeler on the first node,
# the actors on the others (LFH_ACTORS_PER_NODE each; on a one-node allocation they share the
# first), taking their draws from the learner's WorkOrders (actor.work: demand). The DDS peers are the
# allocation's hosts (transport.hosts, interface auto: no per-host config). The run folder must
# be on a path every node sees; each process logs to RUN_DIR/logs/<process>.log.
#
#   sbatch [--nodes N] [--time T] launch_scripts/slurm/experiment.sbatch CONFIG RUN_DIR [--set K=V ...]
#
# Submit from the checkout (or set LFH_SRC to it): the batch script runs from Slurm's spool.
# Binaries: LFH_BIN, else the checkout's build/bin. Stopping: scancel, or the time limit with
# the --signal below, sends SIGTERM: the learner checkpoints and everything leaves the domain.
# Submitting the same command again resumes from the newest checkpoint, one step after it.
# The comparison (methods x seeds) as a job array: launch_scripts/slurm/comparison.sbatch.
#SBATCH --job-name=lfh
#SBATCH --signal=B:TERM@120
#SBATCH --output=lfh-%j.out
#SBATCH --open-mode=append
set -euo pipefail
src="${LFH_SRC:-${SLURM_SUBMIT_DIR:-$(pwd)}}"
exec bash "$src/launch_scripts/slurm/run.sh" "$@"
