# Sourced by the Slurm tests (tests/launch/test_slurm*.sh): munged started (or the running one
# used) and checked. Needs `dir` and `fail` (tests/support/shell.sh or the test's own).

# slurm_munge: a munge daemon answering on the default socket; its key made once if the package
# left none. Sets started_munged=1 when it started one (the test stops it on exit).
started_munged=0
slurm_munge() {
  mkdir -p /run/munge /var/lib/munge /var/log/munge /etc/munge
  [ -s /etc/munge/munge.key ] || { dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2> /dev/null; chmod 400 /etc/munge/munge.key; }
  munge -n > /dev/null 2>&1 && return 0  # one that ran before answers: used, and left running
  # None answers: none runs, or one is on its way out (a previous test's): wait it out, start ours.
  for _ in $(seq 1 20); do pgrep -x munged > /dev/null || break; sleep 0.5; done
  pkill -KILL -x munged 2> /dev/null || true
  munged --force 2> "$dir/munged.err" || fail "munged did not start: $(cat "$dir/munged.err")"
  started_munged=1
  for _ in $(seq 1 20); do munge -n > /dev/null 2>&1 && break; sleep 0.5; done
  munge -n > /dev/null 2>&1 || fail "munge cannot make a credential (munged not answering)"
}

# slurm_stop_munge: the munged slurm_munge started, stopped, and gone before this returns (the
# next test must not find it on its way out).
slurm_stop_munge() {
  [ "$started_munged" = 1 ] || return 0
  pkill -x munged 2> /dev/null || true
  for _ in $(seq 1 20); do pgrep -x munged > /dev/null || return 0; sleep 0.25; done
  pkill -KILL -x munged 2> /dev/null || true
}

# slurm_conf_base PORT: the lines of a test cluster's slurm.conf that do not depend on its nodes
# (root daemons, munge, no cgroups, state and per-node spool, pid and log files under `dir`,
# slurmctld on PORT and slurmd on PORT + 1).
slurm_conf_base() {
  mkdir -p "$dir/state"
  cat << CONF
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool-%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd-%n.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd-%n.log
SlurmctldPort=$1
SlurmdPort=$(($1 + 1))
CONF
}

# slurm_skip_without_tools NAME: exit 77 (ctest: skipped) naming what is missing.
slurm_skip_without_tools() {
  [ "$(id -u)" = 0 ] || { echo "$1: SKIPPED: needs root to run slurmctld and slurmd"; exit 77; }
  for c in munged slurmctld slurmd sbatch squeue scancel scontrol; do
    command -v "$c" > /dev/null || { echo "$1: SKIPPED: no '$c' (Debian packages slurm-wlm and munge)"; exit 77; }
  done
}
