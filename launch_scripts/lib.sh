# Shared by the launchers (sourced, not run). Experiments are lfh-experiment's (runner/, plans in
# experiments/): run_local.sh, run_comparison.sh and pretrain.sh install, build and hand it
# their plan (lfh_launch). What stays here is for run_lab.sh's processes on one host: the setup
# of a run folder, starting processes, supervising and stopping them. lfh_setup sets what the
# rest use: run_dir, bin, common (--config ... [--domain ...]), experiment; the caller traps
# INT/TERM with lfh_interrupted.

pids=()
names=()
learner_pid=""
progress_pid=""

# lfh_setup EXPERIMENT CONFIG DOMAIN [ROLES]: installs what is missing (unless LFH_SKIP_INSTALL=1),
# builds, validates CONFIG for the roles this host runs (lfh-config check --role ROLES, default
# every role), then the launcher's own lfh_check_config CONFIG
# when it defines one; a bad config exits 2 before any run folder exists) and makes
# runs/EXPERIMENT/ with the config used in it. LFH_BIN=DIR runs the binaries in DIR
# instead and builds nothing; LFH_RUNS=DIR puts the run folder in DIR instead of runs/.
lfh_setup() {
  experiment="$1"
  lfh_install_and_build
  "$bin/lfh-config" --config "$2" check --role "${4:-learner,actor,relabeler,robot}" || exit 2
  if declare -F lfh_check_config > /dev/null; then lfh_check_config "$2"; fi
  run_dir="${LFH_RUNS:-runs}/$experiment"
  mkdir -p "$run_dir/logs"
  cp "$2" "$run_dir/config.yaml"
  # The config's transport.domain_id, unless LFH_DOMAIN (the third argument) overrides it, said.
  common=(--config "$2")
  if [ -n "$3" ]; then
    common+=(--domain "$3")
    echo "$(basename "$0" .sh): LFH_DOMAIN=$3 overrides the config's transport.domain_id ($("$bin/lfh-config" --config "$2" get transport.domain_id))"
  fi
  # Threads: three libtorch processes and llvmpipe must not oversubscribe two cores.
  export OMP_NUM_THREADS=1 LP_NUM_THREADS=1
  # However the launcher ends (a failed command under set -e too), nothing it started outlives
  # it to hold a run's lock.
  trap lfh_stop_all EXIT
}

# lfh_need_config CONFIG: exits (2) naming CONFIG unless it is a readable file.
lfh_need_config() {
  [ -f "$1" ] && [ -r "$1" ] && return 0
  echo "$(basename "$0" .sh): config '$1' is not a readable file" >&2
  exit 2
}

# lfh_method METHOD: what a method name means (experiments/methods.yaml, through lfh-experiment
# method; it names what is wrong with a bad one and exits 2). Sets METHOD_SETS (--set KEY=VALUE
# pairs every process of the method's runs takes) and RELABELER (1: the method's learner trains
# on hindsight, so it runs a relabeler). Needs `bin` (lfh_setup).
lfh_method() {
  local sets
  sets="$("$bin/lfh-experiment" method --sets "$1")" || exit 2
  METHOD_SETS=()
  local s
  while IFS= read -r s; do METHOD_SETS+=(--set "$s"); done <<< "$sets"
  case "$("$bin/lfh-config" "${METHOD_SETS[@]}" get learner.algorithm)" in
    lfh | lfh-ppo) RELABELER=1 ;;
    *) RELABELER=0 ;;
  esac
}

# lfh_launch PLAN EXPERIMENT [experiment] [config] [lfh-experiment run options...]: installs
# what is missing (unless LFH_SKIP_INSTALL=1), builds (unless LFH_BIN=DIR names prebuilt
# binaries), then becomes `lfh-experiment run PLAN` (exec: signals reach it, and it holds the
# binaries' in-use lock until it ends). The experiment's name and config may be given first,
# as the launchers always took them; every other setting is an option of lfh-experiment
# (--set KEY=VALUE on the plan, --runs DIR, --domain D).
lfh_launch() {
  local plan="$1" experiment="$2" args=()
  shift 2
  if [ $# -gt 0 ] && [[ "$1" != -* ]]; then experiment="$1"; shift; fi
  if [ $# -gt 0 ] && [[ "$1" != -* ]]; then lfh_need_config "$1"; args+=(--config "$1"); shift; fi
  lfh_refuse_old_settings
  lfh_install_and_build
  exec "$bin/lfh-experiment" run "$plan" --experiment "$experiment" "${args[@]}" "$@"
}

# The environment variables that were experiment settings before lfh-experiment: refused, each
# with its replacement, so that a setting is never silently ignored.
lfh_refuse_old_settings() {
  local v new
  for v in LFH_METHODS:"--set methods=[grpo,lfh]" LFH_SEEDS:"--set seeds=[1,2,3]" LFH_SUITES:"--set suites=[heldout_push]" \
           LFH_INIT:"--set init=sft (or scratch, or a checkpoint folder)" LFH_PARALLEL:"--set lanes=2" \
           LFH_EVAL_EPISODES:"--set eval_episodes=8" LFH_DEMO_GROUPS:"--set demos.groups=600" LFH_DOMAIN:"--domain D" \
           LFH_RUNS:"--runs DIR" LFH_RESTART:"--set supervision.restart=true" LFH_STALE_S:"--set supervision.stale_s=60" \
           LFH_RESTART_MAX:"--set supervision.restart_max=10" LFH_RESTART_CAP_S:"--set supervision.restart_cap_s=30" \
           LFH_STOP_S:"--set supervision.stop_s=60" LFH_TORCH_THREADS:"--set torch_threads=2"; do
    new="${v#*:}" v="${v%%:*}"
    if [ -n "${!v+x}" ]; then
      echo "$(basename "$0" .sh): $v is no longer read: an experiment's settings are its plan's (experiments/README.md); give $new" >&2
      exit 2
    fi
  done
}

# lfh_install_and_build: install_deps.sh unless LFH_SKIP_INSTALL=1; build.sh unless LFH_BIN=DIR
# names prebuilt binaries; sets `bin` and holds its in-use lock (build.sh refuses to relink under it).
lfh_install_and_build() {
  [ "${LFH_SKIP_INSTALL:-0}" = 1 ] || launch_scripts/install_deps.sh
  if [ -n "${LFH_BIN:-}" ]; then
    bin="$LFH_BIN"
    [ -x "$bin/lfh-learner" ] || { echo "$(basename "$0" .sh): LFH_BIN=$bin has no lfh-learner" >&2; exit 2; }
  else
    launch_scripts/build.sh
    bin=build/bin
  fi
  exec {lfh_in_use}>>"$bin/../.in-use"
  flock -s "$lfh_in_use"
}

# lfh_config_get CONFIG KEY [--set K=V ...]: one setting of CONFIG as every process reads it
# (defaults included), through lfh-config; exits 2 with its error for a bad config or key.
lfh_config_get() {
  local cfg="$1" key="$2"
  shift 2
  "$bin/lfh-config" --config "$cfg" "$@" get "$key" || exit 2
}

# lfh_follow LOG FILTER ARGS...: FILTER ARGS reads what is appended to LOG from now on (an
# earlier attempt's lines stay out; whenever tail gets going, nothing written after this call is
# missed), in the background; progress_pid is tail's own pid, so stopping it ends the filter
# too (no tail left following the file).
lfh_follow() {
  local log="$1"
  shift
  touch "$log"
  (exec tail -c "+$(($(stat -c %s "$log") + 1))" -F "$log" 2>/dev/null) > >("$@") &
  progress_pid=$!
}
# lfh_metrics_progress STEPS [LABEL]: a terminal line per metrics.jsonl line (LABEL before the
# step: runs side by side share the terminal).
lfh_metrics_progress() {
  jq --unbuffered -r --arg me "$(basename "$0" .sh)" --arg n "$1" --arg run "${2:+$2 }" \
    '"\($me):   \($run)step \(.step)/\($n) | rollouts \(.rollouts) | success \(.train_success * 100 | round / 100) | kept \(.groups_kept * 100 | round / 100) | loss \(.loss * 10000 | round / 10000)"'
}

# lfh_stop PID...: SIGINT (and SIGCONT, in case one was stopped), then SIGKILL for any still
# running after LFH_STOP_S (60) seconds: a hung process must not hang the launcher too.
lfh_stop() {
  local p t=0
  for p in "$@"; do kill -INT "$p" 2>/dev/null && kill -CONT "$p" 2>/dev/null || true; done
  for p in "$@"; do
    while kill -0 "$p" 2>/dev/null && [ "$t" -lt $((${LFH_STOP_S:-60} * 10)) ]; do sleep 0.1; t=$((t + 1)); done
    if kill -0 "$p" 2>/dev/null; then
      echo "$(basename "$0" .sh): process $p did not stop within ${LFH_STOP_S:-60} s of SIGINT; killed" >&2
      kill -KILL "$p" 2>/dev/null || true
    fi
    wait "$p" 2>/dev/null || true
  done
}

lfh_stop_all() {
  # The learner first: it checkpoints and publishes its last weights while the others still run.
  if [ -n "$learner_pid" ]; then lfh_stop "$learner_pid"; fi
  learner_pid=""
  if [ -n "$progress_pid" ]; then kill "$progress_pid" 2>/dev/null || true; fi
  progress_pid=""
  [ "${#pids[@]}" -eq 0 ] || lfh_stop "${pids[@]}"
  pids=()
  names=()
}

lfh_interrupted() {
  echo "$(basename "$0" .sh): interrupted, stopping every process (the learner checkpoints)"
  lfh_stop_all
  exit 130
}

# lfh_start NAME LOG CMD...: runs CMD in the background, remembered for lfh_stop_all. Its
# output is the log (every log line goes there once, and so does anything a crash prints).
lfh_start() {
  local name="$1" log="$2"
  shift 2
  "$@" >>"$log" 2>&1 &
  pids+=($!)
  names+=("$name")
}

# Checks the started processes. A dead one stops everything, naming it and its exit code; so
# does a process the supervisor (lfh-status --fail-stale) found silent. (Restarts with back-off
# are lfh-experiment's: supervision.restart in a plan.)
lfh_check_alive() {
  for i in "${!pids[@]}"; do
    kill -0 "${pids[$i]}" 2>/dev/null && continue
    local rc=0
    wait "${pids[$i]}" || rc=$?
    if [ "${names[$i]}" = supervisor ] && [ "$rc" = 3 ]; then
      echo "$(basename "$0" .sh): $(tail -n 1 "$1/supervisor.log"); stopping the run" >&2
    else
      echo "$(basename "$0" .sh): ${names[$i]} exited with code $rc (see ${1:-the logs})" >&2
    fi
    lfh_stop_all
    exit 1
  done
}

# Lines in a metrics JSONL (0 when there is none): the learner steps a run has done.
lfh_steps_done() { [ -s "$1" ] && wc -l < "$1" || echo 0; }
# lfh_has_checkpoint DIR: DIR (a run's checkpoints/) holds a step_* checkpoint to resume from,
# a kept one or the learner's resume point (DIR/resume: the newest step between kept ones).
lfh_has_checkpoint() { [ -d "$1" ] && { ls "$1"; ls "$1/resume" 2> /dev/null || true; } | grep -q step_; }

# lfh_start_learner RUN_DIR INIT LOG ARGS...: the run's learner in the background (learner_pid),
# resumed from RUN_DIR's newest checkpoint or resume point when there is one, else from INIT.
lfh_start_learner() {
  local rdir="$1" init="$2" llog="$3" resume=()
  shift 3
  # A run with a checkpoint continues; one killed before its first has nothing to resume, and
  # the learner refuses a fresh start over its metrics unless told to move them aside.
  if lfh_has_checkpoint "$rdir/checkpoints"; then
    resume=(--resume)
  elif [ -s "$rdir/metrics.jsonl" ] || [ -s "$rdir/eval.jsonl" ]; then
    resume=(--force-new)
  fi
  LFH_TORCH_THREADS="${LFH_TORCH_THREADS:-2}" "$bin/lfh-learner" "$@" train --init "$init" \
    --checkpoint-dir "$rdir/checkpoints" --metrics "$rdir/metrics.jsonl" "${resume[@]}" 2>>"$llog" &
  learner_pid=$!
}

