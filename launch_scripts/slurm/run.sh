#!/usr/bin/env bash
# The body of the Slurm job scripts (experiment.sbatch, comparison.sbatch), run inside an
# allocation: one training run, learner and relabeler on the first node, actors on the others.
# Usage (from a job script): run.sh CONFIG RUN_DIR [--set K=V ...]; see experiment.sbatch.
set -euo pipefail
src="${LFH_SRC:-${SLURM_SUBMIT_DIR:-$(pwd)}}"
[ -f "$src/launch_scripts/lib.sh" ] || { echo "slurm/run.sh: $src is not an lfh checkout (set LFH_SRC)" >&2; exit 2; }
[ $# -ge 2 ] || { echo "usage: run.sh CONFIG RUN_DIR [--set K=V ...] (inside a Slurm allocation)" >&2; exit 2; }
config="$1" run_dir="$2"
shift 2
sets=("$@")
bin="${LFH_BIN:-$src/build/bin}"
per_node="${LFH_ACTORS_PER_NODE:-1}"
source "$src/launch_scripts/lib.sh"
source "$src/launch_scripts/slurm/hosts.sh"
mkdir -p "$run_dir/logs"

# The allocation's hosts as addresses, the first node's first: the learner's host.
mapfile -t nodes < <(lfh_slurm_nodes)
mapfile -t addrs < <(for n in "${nodes[@]}"; do lfh_host_address "$n"; done)
hosts="[$(IFS=,; echo "${addrs[*]}")]"
actor_nodes=("${nodes[@]:1}")
[ "${#actor_nodes[@]}" -gt 0 ] || actor_nodes=("${nodes[0]}")
n_actors=$(( ${#actor_nodes[@]} * per_node ))

# The run's config: what every process reads (lfh-config dump). The actors take their work from
# the learner's WorkOrders (actor.work: demand), so any number fills B, and one that dies or
# whose node is lost has its open draws moved to the others.
base=(--config "$config" --set "transport.hosts=$hosts" --set transport.interface=auto "${sets[@]}")
"$bin/lfh-config" "${base[@]}" --set actor.work=demand dump > "$run_dir/config.yaml"
run=(--config "$run_dir/config.yaml")
init="${LFH_INIT:-$src/data/base_policy}"  # the initial checkpoint of a fresh run
resume=()
lfh_has_checkpoint "$run_dir/checkpoints" && resume=(--resume)
echo "slurm/run.sh: job ${SLURM_JOB_ID:-?} on ${nodes[*]} ($hosts); $n_actors actor(s); ${resume[*]:-fresh}"

# One srun step per process (--overlap: several on a node).
steps=()
step() {  # step NODE NAME CMD...
  local node="$1" name="$2"
  shift 2
  srun --nodes=1 --ntasks=1 --overlap -w "$node" --kill-on-bad-exit=0 "$@" >> "$run_dir/logs/$name.log" 2>&1 &
  steps+=($!)
}
stop_all() {
  trap - TERM INT
  echo "slurm/run.sh: stopping (the learner checkpoints)"
  [ -n "${learner:-}" ] && kill -TERM "$learner" 2> /dev/null || true
  wait "${learner:-}" 2> /dev/null || true
  for s in "${steps[@]}"; do kill -TERM "$s" 2> /dev/null || true; done
  wait 2> /dev/null || true
}
trap 'stop_all; exit 143' TERM INT

# LFH_RELABELER=0: no relabeler (GRPO, whose learner takes no hindsight).
[ "${LFH_RELABELER:-1}" = 0 ] || step "${nodes[0]}" relabeler "$bin/lfh-relabeler" "${run[@]}"
i=0
for node in "${actor_nodes[@]}"; do
  for _ in $(seq 1 "$per_node"); do
    step "$node" "actor$i" "$bin/lfh-actor" "${run[@]}" --id "$i"
    i=$((i + 1))
  done
done
srun --nodes=1 --ntasks=1 --overlap -w "${nodes[0]}" env LFH_TORCH_THREADS="${LFH_TORCH_THREADS:-2}" \
  "$bin/lfh-learner" "${run[@]}" train --init "$init" --checkpoint-dir "$run_dir/checkpoints" \
  --metrics "$run_dir/metrics.jsonl" "${resume[@]}" >> "$run_dir/logs/learner.log" 2>&1 &
learner=$!
rc=0
wait "$learner" || rc=$?
learner=""
stop_all
echo "slurm/run.sh: the learner exited with $rc"
exit "$rc"
