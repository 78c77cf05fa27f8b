#!/usr/bin/env bash
# One lfh training run on a Slurm allocation: the learner and the relabeler on the first node,
# the actors on the others (one per CPU the job has there; on a one-node allocation beside the
# learner), taking their draws from the learner's WorkOrders (actor.work: demand). The DDS peers
# are the allocation's hosts (transport.hosts, interface auto: no per-host config). The run folder
# must be on a path every node sees; each process logs to RUN_DIR/logs/<process>.log.
#
#   sbatch [--nodes N] [--time T] [-c CPUS] launch_scripts/slurm/experiment.sbatch CONFIG RUN_DIR [--set K=V ...]
#
# What it asks for (each overridable on the sbatch command line): one task per node with 4 CPUs
# and 2 GB per CPU. A lost node does not end the job (--no-kill): the learner deals its open draws
# to the actors it still hears. Three minutes before the time limit Slurm sends SIGUSR1: every
# process stops cleanly (the learner checkpoints) and the job requeues itself, resuming from that
# checkpoint. scancel (SIGTERM) stops the same way without a requeue; submitting the same command
# again resumes. Submit from the checkout (or set LFH_SRC to it): the batch script runs from
# Slurm's spool. Binaries: LFH_BIN, else the checkout's build/bin. The comparison (methods x
# seeds) as a job array: launch_scripts/slurm/comparison.sbatch. docs/DEPLOYMENT.md, "Slurm".
#SBATCH --job-name=lfh
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=2G
#SBATCH --signal=B:USR1@180
#SBATCH --requeue
#SBATCH --no-kill
#SBATCH --output=lfh-%j.out
#SBATCH --open-mode=append
set -euo pipefail
src="${LFH_SRC:-${SLURM_SUBMIT_DIR:-$(pwd)}}"
exec bash "$src/launch_scripts/slurm/run.sh" "$@"
