# Sourced by the Slurm job scripts: the allocation's nodes, their addresses and CPUs.

# The allocation's node names, one per line, in Slurm's order (the first runs the learner).
lfh_slurm_nodes() {
  [ -n "${SLURM_JOB_NODELIST:-}" ] || { echo "not inside a Slurm allocation (no SLURM_JOB_NODELIST)" >&2; return 2; }
  scontrol show hostnames "$SLURM_JOB_NODELIST"
}

# lfh_host_address NAME: NAME's IPv4 address as the other nodes reach it. A name that resolves
# to a loopback address (Debian maps the own hostname to 127.0.1.1) is this host alone: 127.0.0.1.
lfh_host_address() {
  local a
  a=$(getent ahostsv4 "$1" | awk 'NR == 1 {print $1}')
  [ -n "$a" ] || { echo "cannot resolve node '$1' (getent ahostsv4)" >&2; return 2; }
  case "$a" in 127.*) echo 127.0.0.1 ;; *) echo "$a" ;; esac
}

# lfh_cpus_per_node: the job's CPUs on each node, one line per node in node order, from
# SLURM_JOB_CPUS_PER_NODE ("4(x2),2" is 4, 4, 2).
lfh_cpus_per_node() {
  local spec="${SLURM_JOB_CPUS_PER_NODE:?not inside a Slurm allocation (no SLURM_JOB_CPUS_PER_NODE)}" part n k
  IFS=, read -ra parts <<< "$spec"
  for part in "${parts[@]}"; do
    if [[ "$part" =~ ^([0-9]+)\(x([0-9]+)\)$ ]]; then
      n="${BASH_REMATCH[1]}"
      for k in $(seq 1 "${BASH_REMATCH[2]}"); do echo "$n"; done
    else
      echo "$part"
    fi
  done
}

# lfh_newest_step DIR: the step of the newest checkpoint or resume point in DIR (a run's
# checkpoints/), 0 when there is none.
lfh_newest_step() {
  local n
  n=$({ ls "$1" 2> /dev/null || true; ls "$1/resume" 2> /dev/null || true; } |
    sed -n 's/^step_0*\([0-9][0-9]*\)$/\1/p' | sort -n | tail -n 1)
  echo "${n:-0}"
}
