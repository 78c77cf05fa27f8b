#!/usr/bin/env bash
# launch_scripts/slurm/ on a three-node Slurm cluster this test builds in network namespaces: one
# namespace per node (its own address on a bridge in a fourth, its own hostname in a UTS
# namespace, /etc/hosts naming the three), slurmctld beside node 1's slurmd, munge shared. A job
# runs experiment.sbatch with a shipped config (launch_scripts/configs/compose.yaml at a tiny
# size): the learner on node 1, an actor on each of nodes 2 and 3, each bound to its node's
# address; it must train every step. A second job loses node 3 mid-run (its link cut, its
# slurmd and processes killed): the job must not end (--no-kill), and the learner finishes every
# step with node 2's actor.
# Needs root, ip netns, unshare and slurm-wlm + munge; exits 77 (ctest: skipped) otherwise.
# Usage: test_slurm_nodes.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
source "$src/tests/support/slurm.sh"
slurm_skip_without_tools test_slurm_nodes
for c in ip unshare nsenter jq; do command -v "$c" > /dev/null || { echo "test_slurm_nodes: SKIPPED: no '$c'"; exit 77; }; done
tag="$$"
sw="lfhqs$tag"
ip netns add "$sw" 2> /dev/null || { echo "test_slurm_nodes: SKIPPED: cannot create a network namespace"; exit 77; }
on_exit() {
  for h in 1 2 3; do
    for p in $(ip netns pids "lfhq$h$tag" 2> /dev/null); do kill -KILL "$p" 2> /dev/null || true; done
    ip netns del "lfhq$h$tag" 2> /dev/null || true
    rm -rf "/etc/netns/lfhq$h$tag"
  done
  ip netns del "$sw" 2> /dev/null || true
  slurm_stop_munge
}
on_fail() {
  for f in "$dir"/job-*.out "$dir"/slurmctld.log; do [ -f "$f" ] && { echo "== $f"; tail -n 15 "$f"; }; done
  for f in "$dir"/run*/logs/*.log; do [ -f "$f" ] && { echo "== $f"; tail -n 6 "$f"; }; done
}
net="10.232.$((tag % 200))"
in_sw() { ip netns exec "$sw" "$@"; }
on() { local h="$1"; shift; ip netns exec "lfhq$h$tag" "$@"; }
in_sw ip link add br0 type bridge
in_sw ip link set br0 up
for h in 1 2 3; do
  ip netns add "lfhq$h$tag"
  ip link add "q$h$tag" type veth peer name "r$h$tag"
  ip link set "q$h$tag" netns "lfhq$h$tag"
  ip link set "r$h$tag" netns "$sw"
  in_sw ip link set "r$h$tag" master br0
  in_sw ip link set "r$h$tag" up
  on "$h" ip link set lo up
  on "$h" ip addr add "$net.$h/24" dev "q$h$tag"
  on "$h" ip link set "q$h$tag" up
  mkdir -p "/etc/netns/lfhq$h$tag"  # ip netns exec mounts these over /etc inside the namespace
  printf '127.0.0.1 localhost\n%s.1 lfhnode1\n%s.2 lfhnode2\n%s.3 lfhnode3\n' "$net" "$net" "$net" \
    > "/etc/netns/lfhq$h$tag/hosts"
done
slurm_munge

port=$((19000 + tag % 2000))
{
  printf 'ClusterName=lfhnodes\nSlurmctldHost=lfhnode1(%s.1)\n' "$net"
  slurm_conf_base "$port"
  cat << CONF
SlurmdTimeout=10
ReturnToService=2
KillWait=30
NodeName=lfhnode1 NodeAddr=$net.1 CPUs=2 RealMemory=2048 State=UNKNOWN
NodeName=lfhnode2 NodeAddr=$net.2 CPUs=2 RealMemory=2048 State=UNKNOWN
NodeName=lfhnode3 NodeAddr=$net.3 CPUs=2 RealMemory=2048 State=UNKNOWN
PartitionName=lfh Nodes=lfhnode[1-3] Default=YES MaxTime=INFINITE State=UP
CONF
} > "$dir/slurm.conf"
export SLURM_CONF="$dir/slurm.conf"
# Daemons enter only the node's network namespace (nsenter), not `ip netns exec`'s fresh /sys,
# which lacks the cgroup hierarchy slurmd reads at start; their own mount and UTS namespaces give
# them the node's /etc/hosts and hostname. Jobs and their steps inherit both.
daemon() {  # daemon HOST NAME CMD...: CMD in HOST's namespace under the hostname NAME
  local h="$1" name="$2"
  shift 2
  nsenter --net="/run/netns/lfhq$h$tag" unshare --mount --uts sh -c '
    mount --bind "$1" /etc/hosts && hostname "$0" && shift && exec "$@"' \
    "$name" "/etc/netns/lfhq$h$tag/hosts" "$@" > "$dir/$name-$1.out" 2>&1 &
  pids+=($!)
}
daemon 1 lfhnode1 slurmctld -D -f "$SLURM_CONF"
for h in 1 2 3; do daemon "$h" "lfhnode$h" slurmd -D -f "$SLURM_CONF"; done
idle() { on 1 sinfo -h -N -o %t 2> /dev/null | grep -c idle || true; }
for _ in $(seq 1 60); do
  [ "$(idle)" = 3 ] && break
  sleep 1
done
[ "$(idle)" = 3 ] || fail "the three nodes never came up idle: $(on 1 sinfo -N 2>&1; tail -n 5 "$dir"/*.out)"

tiny=(--set experiment=slurm-nodes --set transport.domain_id=79 --set learner.groups_per_step=2 --set learner.epochs=1
      --set learner.micro_batch=64 --set learner.global_batch=128 --set learner.checkpoint_every=1
      --set learner.hindsight_timeout_s=20 --set actor.k=2 --set actor.max_steps=6 --set actor.groups_per_version=2)
submit() {  # submit RUN_DIR STEPS [sbatch options...]: prints the job id
  local rd="$1" steps="$2"
  shift 2
  (cd "$src" && on 1 sbatch --parsable --nodes=3 -c 2 --mem-per-cpu=256M "$@" \
    --export=ALL,LFH_BIN="$bin",LFH_SRC="$src",LFH_LEARNER_CPUS=1,LFH_ACTORS_PER_NODE=1 -o "$dir/job-%j.out" \
    launch_scripts/slurm/experiment.sbatch launch_scripts/configs/compose.yaml "$rd" "${tiny[@]}" \
    --set learner.steps="$steps")
}
gone() { [ -z "$(on 1 squeue -h -j "$1" 2> /dev/null)" ]; }
metric_steps() { [ -s "$1/metrics.jsonl" ] && jq -r .step "$1/metrics.jsonl" | tr '\n' ' ' || true; }
lines() { if [ -s "$1" ]; then wc -l < "$1"; else echo 0; fi; }

# 1. Three nodes train: the learner on node 1, one actor on each of the others, each on its address.
job=$(submit "$dir/run1" 4 --wait) || fail "job 1 failed"
[ "$(metric_steps "$dir/run1")" = "1 2 3 4 " ] || fail "job 1 steps: '$(metric_steps "$dir/run1")'"
grep -q "transport: interface $net.1 " "$dir/run1/logs/learner.log" || fail "the learner is not on node 1's address"
grep -q "transport: interface $net.2 " "$dir/run1/logs/actor0.log" || fail "actor 0 is not on node 2's address"
grep -q "transport: interface $net.3 " "$dir/run1/logs/actor1.log" || fail "actor 1 is not on node 3's address"
for a in actor0 actor1; do
  grep -q "done: [1-9]" "$dir/run1/logs/$a.log" || fail "$a rolled nothing: $(tail -n 4 "$dir/run1/logs/$a.log")"
done

# 2. Node 3 lost mid-run: the job goes on and the learner finishes with node 2's actor.
job=$(submit "$dir/run2" 12)
for _ in $(seq 1 180); do
  [ "$(lines "$dir/run2/metrics.jsonl")" -ge 2 ] && break
  gone "$job" && fail "job 2 ended before node 3 was lost"
  sleep 1
done
[ "$(lines "$dir/run2/metrics.jsonl")" -ge 2 ] || fail "job 2 made no two steps in 180 s"
lost_at=$(lines "$dir/run2/metrics.jsonl")
in_sw ip link set "r3$tag" down
for p in $(ip netns pids "lfhq3$tag"); do kill -KILL "$p" 2> /dev/null || true; done
for _ in $(seq 1 300); do gone "$job" && break; sleep 1; done
gone "$job" || fail "job 2 still running 300 s after node 3 was lost: $(metric_steps "$dir/run2")"
[ "$(metric_steps "$dir/run2")" = "$(seq -s ' ' 1 12) " ] ||
  fail "with node 3 lost after step $lost_at the steps are '$(metric_steps "$dir/run2")', not 1..12"
grep -q "the learner exited with 0" "$dir/job-$job.out" || fail "job 2's learner did not end well: $(tail -n 5 "$dir/job-$job.out")"
grep -q "actor1 stopped or fell silent" "$dir/run2/logs/learner.log" ||
  fail "the learner never said node 3's actor fell silent: $(grep -i actor1 "$dir/run2/logs/learner.log" | tail -n 3)"
echo "test_slurm_nodes: passed (three nodes trained; node 3 lost after step $lost_at, the run finished on node 2)"
