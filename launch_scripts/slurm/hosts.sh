# Sourced by the Slurm job scripts: the allocation's nodes and their addresses.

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
