# Shared by run_local.sh and run_comparison.sh (sourced, not run): the setup of a run folder,
# demonstrations and SFT, starting the processes of one training run, supervising them,
# stopping them cleanly, evaluating checkpoints. lfh_setup sets what the rest use: run_dir, bin,
# common (--config ... [--domain ...]), experiment; the caller traps INT/TERM with lfh_interrupted.

pids=()
names=()
cmds=()      # per started process: its command line (printf %q), to start it again
logs_of=()   # per started process: its log
restarts=()  # per started process: how often it was started again
lfh_lock_fds=()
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
  [ "${LFH_SKIP_INSTALL:-0}" = 1 ] || launch_scripts/install_deps.sh
  if [ -n "${LFH_BIN:-}" ]; then
    bin="$LFH_BIN"
    [ -x "$bin/lfh-learner" ] || { echo "$(basename "$0" .sh): LFH_BIN=$bin has no lfh-learner" >&2; exit 2; }
  else
    launch_scripts/build.sh
    bin=build/bin
  fi
  # Held for the launcher's life (and its processes'): build.sh refuses to relink under it.
  exec {lfh_in_use}>>"$bin/../.in-use"
  flock -s "$lfh_in_use"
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

# lfh_method METHOD: what a comparison method name means, or an exit (2) naming what is wrong
# with it. Sets METHOD_SETS (--set KEY=VALUE pairs that every process of the method's runs
# takes; each reads its own section) and RELABELER (1: the method runs a relabeler). LfH
# variants chain options: lfh-lamX (a fixed hindsight_lambda X: the auto lambda off, which a
# config such as compose.yaml turns on), -pullX (the auto lambda, aimed at X times the original
# term's pull rather than equal to it; not with lamX), lfh-autocap, -etaX / -all / -random[X]
# (selection; X the random fraction), -fade (lambda times the share of uninformative original
# groups, each step), -dec (the decoupled hindsight ratio) with -wcapX (its weight cap), -klX
# (KL to the initial policy, beta X, on hindsight samples too), -ppo (LfH on PPO's critic: its
# advantages on the original groups, hindsight GRPO on the relabeled ones), the prompt
# ablations -noobjects / -nonothing / -nounsure, -errX (the oracle judges like a VLM: its 1/0
# rewards wrong with probability 0.5 exp(-|margin| / X), X in metres); every method takes
# -dualX (dual_clip, on every term), -stdX (exploration noise std X from the initial checkpoint
# on), -epN (N update epochs per step) and -lrX (learning rate X written out, lr0.0001: the
# learning-rate sweep).
# The data ablations rephrase-only, reward-only and random-reward take the LfH options too (e.g.
# rephrase-only-dec-fade, to set beside lfh-dec-fade).
# grpo-dense is GRPO on the dense progress reward (actor.reward = progress); ppo is PPO with a
# value head (it takes -dense too).
lfh_method() {
  METHOD_SETS=(--set learner.algorithm=lfh)
  RELABELER=1
  # The base is the name up to its first '-', or a data ablation's hyphenated name.
  local base="${1%%-*}"
  [[ "$1" =~ ^(rephrase-only|reward-only|random-reward)(-.*)?$ ]] && base="${BASH_REMATCH[1]}"
  case "$base" in
    rephrase-only | reward-only | random-reward) METHOD_SETS+=(--set "relabeler.mode=$base") ;;
    grpo) METHOD_SETS=(--set learner.algorithm=grpo); RELABELER=0 ;;
    ppo) METHOD_SETS=(--set learner.algorithm=ppo); RELABELER=0 ;;
    lfh) METHOD_SETS+=(--set relabeler.mode=lfh) ;;
    *) echo "$(basename "$0" .sh): unknown method '$1' (grpo[-options], ppo[-options], lfh[-options], rephrase-only[-options], reward-only[-options], random-reward[-options])" >&2
       exit 2 ;;
  esac
  local opts opt numbered='eta|lam|pull|dual|std|wcap|kl|lr|err'  # the options that end in a number
  local lam=0 pull=0  # lamX fixes lambda, pullX aims the auto lambda: not both
  IFS=- read -ra opts <<< "${1#"$base"}"
  for opt in "${opts[@]}"; do
    if [[ "$opt" =~ ^($numbered) ]] && ! [[ "$opt" =~ ^($numbered)[0-9]+(\.[0-9]+)?$ ]]; then
      echo "$(basename "$0" .sh): '$opt' in method '$1' needs a number (e.g. lam0.5, lr0.0001)" >&2
      exit 2
    fi
    if [[ "$opt" =~ ^ep ]] && ! [[ "$opt" =~ ^ep[1-9][0-9]*$ ]]; then
      echo "$(basename "$0" .sh): '$opt' in method '$1' needs a whole number of epochs (e.g. ep4)" >&2
      exit 2
    fi
    if [[ "$base" =~ ^(grpo|ppo)$ ]] && [ -n "$opt" ] && [[ ! "$opt" =~ ^(std|dual|ep|lr|dense$) ]]; then
      echo "$(basename "$0" .sh): '$opt' in method '$1' is an LfH option ($base takes only stdX, dualX, epN, lrX and dense)" >&2
      exit 2
    fi
    case "$opt" in
      "") ;;
      eta[0-9]*) METHOD_SETS+=(--set relabeler.selection=threshold --set "relabeler.eta=${opt#eta}") ;;
      all | random) METHOD_SETS+=(--set "relabeler.selection=$opt") ;;
      random[0-9]*)
        [[ "$opt" =~ ^random(0?\.[0-9]+|1(\.0+)?)$ ]] || { echo "$(basename "$0" .sh): '$opt' in method '$1': the random fraction is a number in [0, 1] (e.g. random0.7)" >&2; exit 2; }
        METHOD_SETS+=(--set relabeler.selection=random --set "relabeler.fraction=${opt#random}") ;;
      ppo) METHOD_SETS[1]=learner.algorithm=lfh-ppo ;;  # in place of the first pair's lfh
      dec) METHOD_SETS+=(--set learner.hindsight_ratio=decoupled) ;;
      fade) METHOD_SETS+=(--set learner.hindsight_fade=true) ;;
      wcap[0-9]*) METHOD_SETS+=(--set "learner.hindsight_weight_cap=${opt#wcap}") ;;
      kl[0-9]*) METHOD_SETS+=(--set "learner.kl_beta=${opt#kl}" --set learner.kl_hindsight=true) ;;
      noobjects) METHOD_SETS+=(--set relabeler.prompt.objects=false) ;;
      nonothing) METHOD_SETS+=(--set relabeler.prompt.nothing=false) ;;
      nounsure) METHOD_SETS+=(--set relabeler.prompt.unsure=false) ;;
      err[0-9]*) METHOD_SETS+=(--set "relabeler.oracle.error_scale=${opt#err}") ;;
      dense) METHOD_SETS+=(--set actor.reward=progress) ;;
      # Without auto_lambda=false a config's auto lambda would replace X after its first steps.
      lam[0-9]*) METHOD_SETS+=(--set "learner.hindsight_lambda=${opt#lam}" --set learner.auto_lambda=false); lam=1 ;;
      pull[0-9]*) METHOD_SETS+=(--set learner.auto_lambda=true --set "learner.hindsight_pull=${opt#pull}"); pull=1 ;;
      dual[0-9]*) METHOD_SETS+=(--set "learner.dual_clip=${opt#dual}") ;;
      autocap) METHOD_SETS+=(--set learner.auto_cap=true) ;;
      std[0-9]*) METHOD_SETS+=(--set "learner.exploration_std=${opt#std}") ;;
      ep[0-9]*) METHOD_SETS+=(--set "learner.epochs=${opt#ep}") ;;
      lr[0-9]*) METHOD_SETS+=(--set "learner.lr=${opt#lr}") ;;
      *) echo "$(basename "$0" .sh): unknown option '$opt' in method '$1'" >&2; exit 2 ;;
    esac
  done
  if ((lam && pull)); then
    echo "$(basename "$0" .sh): method '$1' has both lamX (a fixed lambda) and pullX (the auto lambda's aim): choose one" >&2
    exit 2
  fi
}

# lfh_config_get CONFIG KEY [--set K=V ...]: one setting of CONFIG as every process reads it
# (defaults included), through lfh-config; exits 2 with its error for a bad config or key.
lfh_config_get() {
  local cfg="$1" key="$2"
  shift 2
  "$bin/lfh-config" --config "$cfg" "$@" get "$key" || exit 2
}

# lfh_once LOCK DONE DO ARGS...: runs `DO ARGS` unless `DONE ARGS` holds, holding LOCK while it
# does and asking DONE again once it has it (another launcher may have done it meanwhile).
lfh_once() {
  local lock="$1" done_fn="$2" do_fn="$3"
  shift 3
  "$done_fn" "$@" && return 0
  local fd
  lfh_lock "$lock" fd
  if ! "$done_fn" "$@"; then "$do_fn" "$@"; fi
  exec {fd}>&-
}

# lfh_record_demos OUT SUITE GROUPS [ACTOR ARGS...]: scripted demonstrations (K = 1) of a suite
# through lfh-record, unless OUT exists.
lfh_record_demos() { lfh_once "$(dirname "$1")/.lock" lfh_demos_exist lfh_record_demos_now "$@"; }
lfh_demos_exist() { [ -s "$1" ]; }
lfh_record_demos_now() {
  local out="$1" suite="$2" groups="$3"
  shift 3
  echo "$(basename "$0" .sh): recording $groups scripted demonstration group(s) on '$suite'"
  lfh_start record "$run_dir/logs/record.log" "$bin/lfh-record" "${common[@]}" --experiment "$experiment.demos" \
    -o "$out.part" --topics TrajectoryGroup --count "$groups"
  # A line per group would flood the terminal: the log takes them, the terminal a count per
  # hundred, read from the log (the actor's group lines) while the actor runs.
  local log="$run_dir/logs/demos-actor.log" before rc=0
  demos_shown=0
  touch "$log"
  before=$(grep -c '\] group [0-9]* ' "$log" || true)
  "$bin/lfh-actor" "${common[@]}" --experiment "$experiment.demos" --demos --suite "$suite" --k 1 \
    --groups "$groups" --seed 7 "$@" 2>>"$log" &
  local actor=$!
  while kill -0 "$actor" 2>/dev/null; do
    lfh_count_demos "$log" "$before" "$groups"
    sleep 1
  done
  wait "$actor" || rc=$?
  [ "$rc" -eq 0 ] || { echo "$(basename "$0" .sh): the demonstrations' lfh-actor exited with code $rc (see $log)" >&2; exit 1; }
  lfh_count_demos "$log" "$before" "$groups"
  wait "${pids[0]}"
  pids=()
  names=()
  mv "$out.part" "$out"
}

# lfh_follow LOG FILTER ARGS...: FILTER ARGS reads what is appended to LOG from now on (an
# earlier attempt's lines stay out; whenever tail gets going, nothing written after this call is
# missed), in the background; progress_pid is tail's own pid, so stopping it ends the filter
# too (no tail left following the file).
lfh_follow() {
  local log="$1"
  shift
  touch "$log"
  (lfh_unlocked exec tail -c "+$(($(stat -c %s "$log") + 1))" -F "$log" 2>/dev/null) > >(lfh_unlocked "$@") &
  progress_pid=$!
}
# lfh_count_demos LOG BEFORE N: prints "demonstrations c/N" for every hundred of the actor's
# group lines in LOG (less BEFORE, an earlier attempt's) passed since the count in demos_shown,
# and once at N; demos_shown becomes the new count.
lfh_count_demos() {
  local c h
  c=$(( $(grep -c '\] group [0-9]* ' "$1" || true) - $2 ))
  for ((h = demos_shown - demos_shown % 100 + 100; h <= c && h < $3; h += 100)); do
    echo "$(basename "$0" .sh):   demonstrations $h/$3"
  done
  if [ "$c" -ge "$3" ] && [ "$demos_shown" -lt "$3" ]; then echo "$(basename "$0" .sh):   demonstrations $3/$3"; fi
  demos_shown=$c
}
# lfh_metrics_progress STEPS [LABEL]: a terminal line per metrics.jsonl line (LABEL before the
# step: runs side by side share the terminal).
lfh_metrics_progress() {
  jq --unbuffered -r --arg me "$(basename "$0" .sh)" --arg n "$1" --arg run "${2:+$2 }" \
    '"\($me):   \($run)step \(.step)/\($n) | rollouts \(.rollouts) | success \(.train_success * 100 | round / 100) | kept \(.groups_kept * 100 | round / 100) | loss \(.loss * 10000 | round / 10000)"'
}

# lfh_sft DEMOS OUT: behaviour cloning into the checkpoint OUT, unless it exists.
lfh_sft() { lfh_once "$(dirname "$2")/.lock" lfh_sft_exists lfh_sft_now "$@"; }
lfh_sft_exists() { [ -f "$2/step_000000/meta.json" ]; }
lfh_sft_now() {
  echo "$(basename "$0" .sh): behaviour cloning (progress in $run_dir/logs/sft.log)"
  LFH_TORCH_THREADS="${LFH_TORCH_THREADS:-2}" "$bin/lfh-learner" "${common[@]}" --experiment "$experiment" sft --demos "$1" \
    --out "$2" --log-file "$run_dir/logs/sft.log"
}

# lfh_eval_matches OUT SUITE: OUT exists and is an evaluation on SUITE (a name or a YAML path);
# an evaluation of another suite in its place is an error, never reused.
lfh_eval_matches() {
  [ -s "$1" ] || return 1
  local had
  had=$(jq -r '.suite' "$1" 2>/dev/null || echo "?")
  if [ "$had" != "$(basename "$2" .yaml)" ]; then
    echo "$(basename "$0" .sh): $1 is an evaluation on '$had', not on '$2': move it away or use another experiment" >&2
    exit 2
  fi
}

# lfh_eval CHECKPOINT SUITE EPISODES OUT LOG [LFH-EVAL ARGS...]: one frozen-policy evaluation
# (lfh-eval, mean action) into OUT, unless it exists; written whole or not at all.
lfh_eval() {
  mkdir -p "$(dirname "$4")"
  lfh_once "$(dirname "$4")/.lock" lfh_eval_done lfh_eval_now "$@"
}
lfh_eval_done() { lfh_eval_matches "$4" "$2"; }
lfh_eval_now() {
  local ck="$1" suite="$2" episodes="$3" out="$4" log="$5"
  shift 5
  echo "$(basename "$0" .sh): evaluating $ck on '$suite' ($episodes episodes per task)"
  # The terminal gets the result line; the per-task progress goes to the log.
  local rc=0
  "$bin/lfh-eval" --checkpoint "$ck" --suite "$suite" --episodes "$episodes" --out "$out.part" "$@" \
    2>>"$log" | sed "s/^/$(basename "$0" .sh):   /" || rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "$(basename "$0" .sh): lfh-eval of $ck exited with code $rc; the end of $log:" >&2
    tail -n 5 "$log" >&2
    exit 1
  fi
  mv "$out.part" "$out"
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
  cmds=()
  logs_of=()
  restarts=()
}

lfh_interrupted() {
  echo "$(basename "$0" .sh): interrupted, stopping every process (the learner checkpoints)"
  lfh_stop_all
  exit 130
}

# lfh_lock FILE VAR: opens FILE on a new descriptor (its number in VAR; close it to release) and
# holds an exclusive lock on it, waiting while another launcher does: two launchers sharing an
# experiment folder take turns on a run or an evaluation instead of writing the same files.
lfh_lock() {
  exec {fd_}>>"$1"
  if ! flock -n "$fd_"; then
    echo "$(basename "$0" .sh): waiting for another launcher working on $(dirname "$1")"
    flock "$fd_"
  fi
  printf -v "$2" %s "$fd_"
  lfh_lock_fds+=("$fd_")
}
# lfh_unlocked CMD...: CMD without the launcher's lock descriptors. A child that inherits one
# holds the lock until it exits; one the launcher does not wait for (the progress filter) would
# keep a finished run locked for a moment after the launcher is done.
lfh_unlocked() {
  local f
  for f in "${lfh_lock_fds[@]}"; do eval "exec $f>&-"; done
  "$@"
}

# lfh_start NAME LOG CMD...: runs CMD in the background, remembered for lfh_stop_all. Its
# output is the log (every log line goes there once, and so does anything a crash prints).
lfh_start() {
  local name="$1" log="$2"
  shift 2
  "$@" >>"$log" 2>&1 &
  pids+=($!)
  names+=("$name")
  cmds+=("$(printf '%q ' "$@")")
  logs_of+=("$log")
  restarts+=(0)
}

# lfh_backoff N: seconds to wait before the N-th restart (1, 2, 4, ... at most LFH_RESTART_CAP_S, 30).
lfh_backoff() {
  local d=$((1 << ($1 > 5 ? 5 : $1)))
  [ "$d" -le "${LFH_RESTART_CAP_S:-30}" ] || d="${LFH_RESTART_CAP_S:-30}"
  echo "$d"
}

# lfh_restart I WHY: starts process I again with its command after the back-off, or, past
# LFH_RESTART_MAX (10) restarts of it, stops the run. Its log gets a line saying why.
lfh_restart() {
  local i="$1" why="$2" n=$((restarts[$1] + 1))
  if [ "$n" -gt "${LFH_RESTART_MAX:-10}" ]; then
    echo "$(basename "$0" .sh): ${names[$i]} $why, restarted ${restarts[$i]} times already; stopping the run" >&2
    lfh_stop_all
    exit 1
  fi
  local d
  d=$(lfh_backoff "$n")
  echo "$(basename "$0" .sh): ${names[$i]} $why; starting it again in $d s (restart $n of ${LFH_RESTART_MAX:-10})" >&2
  echo "--- $(date -Is) $(basename "$0" .sh): $why; restart $n" >> "${logs_of[$i]}"
  sleep "$d"
  lfh_respawn "$i"
  restarts[$i]=$n
}

# lfh_respawn I: process I's command started again, appending to its log (exec: the pid is the
# process itself, so lfh_stop reaches it).
lfh_respawn() {
  eval "exec ${cmds[$1]}" >> "${logs_of[$1]}" 2>&1 &
  pids[$1]=$!
}

# Checks the started processes. A dead one stops everything, naming it and its exit code; so
# does a process the supervisor (lfh-status --fail-stale) found silent. With LFH_RESTART=1 (long
# and cluster runs) a dead process is started again instead, after a back-off, and a silent one
# (hung, stopped) is killed first and then started again; the supervisor itself restarts free.
lfh_check_alive() {
  for i in "${!pids[@]}"; do
    kill -0 "${pids[$i]}" 2>/dev/null && continue
    local rc=0
    wait "${pids[$i]}" || rc=$?
    if [ "${names[$i]}" = supervisor ] && [ "$rc" = 3 ]; then
      local report
      report=$(tail -n 1 "$1/supervisor.log")
      if [ "${LFH_RESTART:-0}" = 1 ]; then
        # "stale: role/id (pid N, ...)": that process is killed; the loop restarts it.
        local stale
        stale=$(sed -n 's/^stale: .* (pid \([0-9]*\),.*/\1/p' <<< "$report")
        echo "$(basename "$0" .sh): $report; killing it to start it again" >&2
        if [ -n "$stale" ]; then kill -KILL "$stale" 2>/dev/null || true; fi
        lfh_respawn "$i"
        continue
      fi
      echo "$(basename "$0" .sh): $report; stopping the run" >&2
    elif [ "${LFH_RESTART:-0}" = 1 ] && [ "${names[$i]}" != supervisor ]; then
      lfh_restart "$i" "exited with code $rc"
      continue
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

# lfh_train_run LABEL RUN_DIR PARTITION INIT STEPS LOG_DIR
# One training run in RUN_DIR (config.yaml, metrics.jsonl, checkpoints/, videos/,
# hindsight_videos/): the relabeler (when RELABELER is 1), the actor and the learner as separate
# processes in DDS partition PARTITION, a progress line per learner step, resumed from RUN_DIR's
# newest checkpoint when there is one. Every process takes the common options, METHOD_SETS (from
# lfh_method) and RUN_SETS (the run's own --set pairs, e.g. its suite and seeds); RUN_DIR's
# config.yaml is what they read (lfh-config dump). Returns at once when the run has STEPS steps
# already.
lfh_train_run() {
  mkdir -p "$2"
  local fd
  lfh_lock "$2/.lock" fd
  lfh_train_run_unlocked "$@"
  exec {fd}>&-
}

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

lfh_train_run_unlocked() {
  local label="$1" rdir="$2" part="$3" init="$4" steps="$5" logs="$6"
  mkdir -p "$logs"
  local done_steps
  done_steps=$(lfh_steps_done "$rdir/metrics.jsonl")
  if [ "$steps" -gt 0 ] && [ "$done_steps" -ge "$steps" ]; then
    echo "$(basename "$0" .sh): $label already has $done_steps steps"
    return 0
  fi
  if lfh_has_checkpoint "$rdir/checkpoints"; then
    echo "$(basename "$0" .sh): $label resumed from its newest checkpoint ($done_steps steps in its metrics)"
  fi
  local run=("${common[@]}" --experiment "$part" "${METHOD_SETS[@]}" "${RUN_SETS[@]}" --set "learner.steps=$steps")
  "$bin/lfh-config" "${run[@]}" dump > "$rdir/config.yaml" || exit 2
  echo "$(basename "$0" .sh): training $label (partition $part); progress:"
  if [ "${RELABELER:-0}" = 1 ]; then
    lfh_start relabeler "$logs/relabeler.log" "$bin/lfh-relabeler" "${run[@]}" \
      --video-every 10 --video-dir "$rdir/hindsight_videos"
  fi
  lfh_start actor "$logs/actor.log" "$bin/lfh-actor" "${run[@]}" --video-every 10 --video-dir "$rdir/videos"
  local llog="$logs/learner.log"
  touch "$llog"  # a resumed run appends: its earlier log stays
  lfh_follow "$rdir/metrics.jsonl" lfh_metrics_progress "$steps" "${LFH_WORKER:+$label}"
  lfh_start_learner "$rdir" "$init" "$llog" "${run[@]}"
  # Liveness from the heartbeats: a process that stops sending them (hung, stopped, killed
  # without a word) stops the run within LFH_STALE_S seconds, named (LFH_RESTART=1: restarts it).
  lfh_start supervisor "$logs/supervisor.log" "$bin/lfh-status" "${run[@]}" --fail-stale "${LFH_STALE_S:-60}"
  # (its report goes to the log; lfh_check_alive shows it)
  local rc learner_restarts=0
  for (( ; ; )); do
    while kill -0 "$learner_pid" 2>/dev/null; do
      lfh_check_alive "$logs"
      sleep 2
    done
    rc=0
    wait "$learner_pid" || rc=$?
    # A learner that died (a signal, an error) resumes from its newest checkpoint; 0 is the end.
    [ "$rc" -ne 0 ] && [ "${LFH_RESTART:-0}" = 1 ] && [ "$learner_restarts" -lt "${LFH_RESTART_MAX:-10}" ] || break
    learner_restarts=$((learner_restarts + 1))
    local d
    d=$(lfh_backoff "$learner_restarts")
    echo "$(basename "$0" .sh): lfh-learner ($label) exited with code $rc; resuming it in $d s (restart $learner_restarts of ${LFH_RESTART_MAX:-10})" >&2
    echo "--- $(date -Is): exited with code $rc; restart $learner_restarts (--resume)" >> "$llog"
    sleep "$d"
    lfh_start_learner "$rdir" "$init" "$llog" "${run[@]}"
  done
  learner_pid=""
  kill "$progress_pid" 2>/dev/null || true
  progress_pid=""
  if [ "$rc" -ne 0 ]; then
    echo "$(basename "$0" .sh): lfh-learner ($label) exited with code $rc:" >&2
    tail -n 5 "$llog" >&2
    lfh_stop_all
    exit 1
  fi
  lfh_stop_all
}

# lfh_eval_checkpoints RUN_DIR SUITE EPISODES OUT_DIR PREFIX LOG
# Frozen-policy evaluation (lfh-eval, mean action) of every checkpoint of a run that has none
# yet: OUT_DIR/PREFIXstep_NNNNNN.json.
lfh_eval_checkpoints() {
  local rdir="$1" suite="$2" episodes="$3" out_dir="$4" prefix="$5" log="$6"
  for ck in "$rdir"/checkpoints/step_*; do
    [ -f "$ck/meta.json" ] || continue
    lfh_eval "$ck" "$suite" "$episodes" "$out_dir/${prefix}$(basename "$ck").json" "$log"
  done
}
