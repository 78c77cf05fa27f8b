#!/usr/bin/env bash
# The body of the Slurm job scripts (experiment.sbatch, comparison.sbatch), run inside an
# allocation: one training run, learner and relabeler on the first node, actors on the others.
# Usage (from a job script): run.sh CONFIG RUN_DIR [--set K=V ...]; see experiment.sbatch.
#
# Each process is one srun step with the CPUs of its role (--cpus-per-task): the learner
# LFH_LEARNER_CPUS (2; its torch threads), the relabeler 1, each actor 1; actors per node are the
# node's CPUs in the job (on a one-node job, what the learner and relabeler leave, at least one),
# or LFH_ACTORS_PER_NODE. A learner on `learner.device: cuda…` asks its step for one GPU
# (--gres=gpu:1). Stopping: SIGTERM to each step's tasks through `scancel -s TERM JOB.STEP`, the
# learner's first (its clean stop checkpoints), never srun's own forced end.
#   SIGUSR1 (the job's --signal, before the time limit): stop, then `scontrol requeue`: the job
#           resumes by itself, from the checkpoint just written. Exit 0; exit 3 (not requeued)
#           when this allocation made no step, so a job that cannot progress does not loop.
#   SIGTERM (scancel, preemption): stop; exit 143. Submitting it again resumes.
set -euo pipefail
src="${LFH_SRC:-${SLURM_SUBMIT_DIR:-$(pwd)}}"
[ -f "$src/launch_scripts/lib.sh" ] || { echo "slurm/run.sh: $src is not an lfh checkout (set LFH_SRC)" >&2; exit 2; }
[ $# -ge 2 ] || { echo "usage: run.sh CONFIG RUN_DIR [--set K=V ...] (inside a Slurm allocation)" >&2; exit 2; }
config="$1" run_dir="$2"
shift 2
sets=("$@")
bin="${LFH_BIN:-$src/build/bin}"
learner_cpus="${LFH_LEARNER_CPUS:-2}"
source "$src/launch_scripts/lib.sh"
source "$src/launch_scripts/slurm/hosts.sh"
mkdir -p "$run_dir/logs"

# The allocation's hosts as addresses, the first node's first: the learner's host.
mapfile -t nodes < <(lfh_slurm_nodes)
mapfile -t addrs < <(for n in "${nodes[@]}"; do lfh_host_address "$n"; done)
mapfile -t cpus < <(lfh_cpus_per_node)
hosts="[$(IFS=,; echo "${addrs[*]}")]"

# The run's config: what every process reads (lfh-config dump). The actors take their work from
# the learner's WorkOrders (actor.work: demand), so any number fills B, and one that dies or
# whose node is lost has its open draws moved to the others.
base=(--config "$config" --set "transport.hosts=$hosts" --set transport.interface=auto "${sets[@]}")
"$bin/lfh-config" "${base[@]}" --set actor.work=demand dump > "$run_dir/config.yaml"
run=(--config "$run_dir/config.yaml")
gres=()
case "$("$bin/lfh-config" "${run[@]}" get learner.device)" in cuda*) gres=(--gres=gpu:1) ;; esac

# Actors: one per CPU of every node but the first; on one node, beside the learner and relabeler.
actor_nodes=() actor_counts=()
if [ "${#nodes[@]}" -gt 1 ]; then
  for k in $(seq 1 $((${#nodes[@]} - 1))); do actor_nodes+=("${nodes[$k]}") actor_counts+=("${cpus[$k]:-1}"); done
else
  left=$(( ${cpus[0]:-1} - learner_cpus - 1 ))
  actor_nodes=("${nodes[0]}") actor_counts=($(( left > 0 ? left : 1 )))
fi
if [ -n "${LFH_ACTORS_PER_NODE:-}" ]; then
  for k in "${!actor_counts[@]}"; do actor_counts[$k]="$LFH_ACTORS_PER_NODE"; done
fi
n_actors=0
for c in "${actor_counts[@]}"; do n_actors=$((n_actors + c)); done
init="${LFH_INIT:-$src/data/base_policy}"  # the initial checkpoint of a fresh run
start_step=$(lfh_newest_step "$run_dir/checkpoints")
resume=()
lfh_has_checkpoint "$run_dir/checkpoints" && resume=(--resume)
echo "slurm/run.sh: job ${SLURM_JOB_ID:-?} on ${nodes[*]} ($hosts), CPUs ${cpus[*]}; learner ${learner_cpus} CPU(s)${gres:+ and a GPU}, $n_actors actor(s); ${resume[*]:-fresh}${resume:+ after step $start_step}"

# One srun step per process (--overlap: several on a node), named lfh-<process>.
steps=() names=()
step() {  # step NODE NAME CPUS CMD...
  local node="$1" name="$2" c="$3"
  shift 3
  srun --nodes=1 --ntasks=1 --cpus-per-task="$c" --overlap -w "$node" -J "lfh-$name" --kill-on-bad-exit=0 "$@" \
    >> "$run_dir/logs/$name.log" 2>&1 &
  steps+=($!) names+=("$name")
}
signal_step() {  # signal_step NAME: SIGTERM to the tasks of the job's step lfh-NAME
  local id
  id=$(squeue -h -s -j "$SLURM_JOB_ID" -o "%i %j" 2> /dev/null | awk -v n="lfh-$1" '$2 == n {print $1; exit}')
  [ -z "$id" ] || scancel -s TERM "$id" 2> /dev/null || true
}
stop_all() {
  trap - TERM INT USR1
  echo "slurm/run.sh: stopping: the learner first (it checkpoints), then the other processes"
  if [ -n "${learner:-}" ]; then
    signal_step learner
    wait "$learner" 2> /dev/null || true
  fi
  for n in "${names[@]}"; do signal_step "$n"; done
  wait 2> /dev/null || true
}
on_time_limit() {
  stop_all
  local now
  now=$(lfh_newest_step "$run_dir/checkpoints")
  if [ "$now" -gt "$start_step" ]; then
    echo "slurm/run.sh: stopped before the time limit after step $now: requeued, it resumes by itself"
    scontrol requeue "$SLURM_JOB_ID"
    exit 0
  fi
  echo "slurm/run.sh: the time limit came before this allocation made a step (still at $start_step): not requeued" >&2
  exit 3
}
trap on_time_limit USR1
trap 'stop_all; echo "slurm/run.sh: cancelled after step $(lfh_newest_step "$run_dir/checkpoints"); submitting it again resumes"; exit 143' TERM INT

# LFH_RELABELER=0: no relabeler (GRPO, whose learner takes no hindsight).
[ "${LFH_RELABELER:-1}" = 0 ] || step "${nodes[0]}" relabeler 1 "$bin/lfh-relabeler" "${run[@]}"
i=0
for k in "${!actor_nodes[@]}"; do
  for _ in $(seq 1 "${actor_counts[$k]}"); do
    step "${actor_nodes[$k]}" "actor$i" 1 "$bin/lfh-actor" "${run[@]}" --id "$i"
    i=$((i + 1))
  done
done
srun --nodes=1 --ntasks=1 --cpus-per-task="$learner_cpus" "${gres[@]}" --overlap -w "${nodes[0]}" -J lfh-learner \
  env LFH_TORCH_THREADS="${LFH_TORCH_THREADS:-$learner_cpus}" \
  "$bin/lfh-learner" "${run[@]}" train --init "$init" --checkpoint-dir "$run_dir/checkpoints" \
  --metrics "$run_dir/metrics.jsonl" "${resume[@]}" >> "$run_dir/logs/learner.log" 2>&1 &
learner=$!
rc=0
wait "$learner" || rc=$?
learner=""
stop_all
echo "slurm/run.sh: the learner exited with $rc"
exit "$rc"
