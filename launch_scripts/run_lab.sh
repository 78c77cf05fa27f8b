#!/usr/bin/env bash
# The paper's real-robot run (docs/LAB.md): one held-out instruction, K = 4 episodes of 30 s
# judged by a person, the dual clip c = 3, one group per learner step; the learner and the
# relabeler on one host, the robot actor on the lab PC wired to the arm.
#
# Usage: launch_scripts/run_lab.sh MODE [experiment] [config] [--install] [--set KEY=VALUE ...]
#                                                                  (config: configs/lab_fr3.yaml)
#   learner   this host: lfh-learner (from LFH_INIT, default data/base_policy) and lfh-relabeler
#   robot     this host: lfh-robot-actor (the page on robot.page_port; its URLs, with the page's
#             token, are printed) and lfh-record of its groups. Installs no package on the robot
#             PC unless --install is given (then only what the build needs: no Slurm, no browser)
#   rehearse  everything here on the sim backend, for each of LFH_METHODS (default "grpo lfh"):
#             the learner, the oracle relabeler standing in for the VLM (lfh-robot-actor
#             --sim-privileged), the robot actor, and a scripted person in headless chromium
#             (tests/npm/person.mjs) giving the sim's verdicts through the page; then the curve
#             runs/<experiment>/rehearsal.png and rehearsal.md. LFH_REHEARSAL_SPEED (0: unpaced)
#             and the config's learner.steps x robot.k set the rollouts (40 x 4 = 160 per method).
# --set KEY=VALUE goes to every process, on top of the config (e.g. a longer watchdog for a
# rehearsal on a loaded host: --set robot.safety.watchdog_s=2); the watchdog and every other
# timing come from the config, never from this script.
# Ctrl-C stops every process cleanly (the learner checkpoints; the robot actor keeps its episodes
# on disk); running it again resumes.
{
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
positional=() user_sets=() install=0
while [ $# -gt 0 ]; do
  case "$1" in
    --install) install=1 ;;
    --set) [ $# -ge 2 ] || { echo "run_lab: --set needs KEY=VALUE" >&2; exit 2; }; user_sets+=(--set "$2"); shift ;;
    --set=*) user_sets+=(--set "${1#--set=}") ;;
    -*) echo "run_lab: unknown option '$1' (--install, --set KEY=VALUE)" >&2; exit 2 ;;
    *) positional+=("$1") ;;
  esac
  shift
done
mode="${positional[0]:-}"
experiment="${positional[1]:-lab}"
config="${positional[2]:-launch_scripts/configs/lab_fr3.yaml}"
case "$mode" in
  learner | robot | rehearse) ;;
  *) echo "run_lab: MODE is learner, robot or rehearse, not '$mode'" >&2; exit 2 ;;
esac
# The robot PC is a real-time machine: nothing is installed on it unless asked.
if [ "$mode" = robot ]; then
  if [ "$install" = 1 ]; then launch_scripts/install_deps.sh --robot; fi
  export LFH_SKIP_INSTALL=1
fi
source launch_scripts/lib.sh
lfh_need_config "$config"
# The config is checked for the roles this host runs (a learner host needs no libfranka).
case "$mode" in
  learner | rehearse) roles=learner,relabeler ;;
  robot) roles=robot ;;
esac
lfh_setup "$experiment" "$config" "${LFH_DOMAIN:-}" "$roles"
common+=("${user_sets[@]}")
trap lfh_interrupted INT TERM
init="${LFH_INIT:-data/base_policy}"

# train_here RUN_DIR PARTITION: the learner and (LfH) the relabeler of one run, in the background.
train_here() {
  local rdir="$1" part="$2"
  mkdir -p "$rdir/logs"
  local run=("${common[@]}" --experiment "$part" "${METHOD_SETS[@]}")
  "$bin/lfh-config" "${run[@]}" dump > "$rdir/config.yaml" || exit 2
  if [ "${RELABELER:-0}" = 1 ]; then
    lfh_start relabeler "$rdir/logs/relabeler.log" "$bin/lfh-relabeler" "${run[@]}" "${RELABELER_SETS[@]}"
  fi
  lfh_start_learner "$rdir" "$init" "$rdir/logs/learner.log" "${run[@]}"
}

steps=$(lfh_config_get "$config" learner.steps "${user_sets[@]}")
RELABELER_SETS=()
case "$mode" in
  learner)
    lfh_method "${LFH_METHOD:-lfh}"
    train_here "$run_dir" "$experiment"
    lfh_follow "$run_dir/metrics.jsonl" lfh_metrics_progress "$steps"
    while kill -0 "$learner_pid" 2> /dev/null; do lfh_check_alive "$run_dir/logs"; sleep 2; done
    lfh_stop_all
    ;;
  robot)
    lfh_start recorder "$run_dir/logs/record.log" "$bin/lfh-record" "${common[@]}" --experiment "$experiment" \
      --topics TrajectoryGroup -o "$run_dir/robot_groups_$(date +%Y%m%d_%H%M%S).mcap"
    rm -f "$run_dir/robot/page_url"
    lfh_start robot "$run_dir/logs/robot.log" "$bin/lfh-robot-actor" "${common[@]}" --experiment "$experiment" \
      --set "robot.dir=$run_dir/robot"
    robot_pid="${pids[-1]}"
    if [ "$(lfh_config_get "$config" robot.reward "${user_sets[@]}")" = web ]; then
      for _ in $(seq 1 600); do
        [ -s "$run_dir/robot/page_url" ] && break
        kill -0 "$robot_pid" 2> /dev/null || { tail -n 5 "$run_dir/logs/robot.log" >&2; exit 1; }
        sleep 0.5
      done
      echo "run_lab: the robot actor's page (open one of these on the lab's tablet; the token is the key):"
      sed -n 's/.*robot page: /  /p' "$run_dir/logs/robot.log" | tail -n 20
    fi
    while kill -0 "$robot_pid" 2> /dev/null; do sleep 1; done
    lfh_stop_all
    ;;
  rehearse)
    [ -d tests/npm/node_modules/puppeteer-core ] && [ -x /usr/bin/chromium ] ||
      { echo "run_lab: the rehearsal's person needs chromium and tests/npm's packages (install_deps.sh)" >&2; exit 2; }
    k=$(lfh_config_get "$config" robot.k "${user_sets[@]}")
    for m in ${LFH_METHODS:-grpo lfh}; do
      lfh_method "$m"
      rdir="$run_dir/$m"
      if [ "$(lfh_steps_done "$rdir/metrics.jsonl")" -ge "$steps" ]; then echo "run_lab: $m already has $steps steps"; continue; fi
      echo "run_lab: rehearsing $m: $steps steps of one group of $k, rewards through the page"
      # The sim stands in for the arm; the oracle, reading the sim's state, for the lab's VLM;
      # every process on this host's loopback; the sim controller's own workspace box (its home
      # pose is above the FR3 box of lab_fr3.yaml). The watchdog is the config's (--set one
      # for a host slower than a lab PC): the scripted person rolls an aborted episode again.
      METHOD_SETS+=(--set transport.interface=127.0.0.1 --set "transport.hosts=[]" --set "transport.peers=[127.0.0.1]"
        --set robot.backend=sim --set robot.cameras.third_person=sim --set robot.cameras.wrist=sim
        --set "robot.safety.workspace_min=[-0.35, -0.40, 0.01]"
        --set "robot.safety.workspace_max=[0.35, 0.40, 0.50]" --set robot.page_bind=127.0.0.1 --set robot.page_port=0 --set "robot.sim_speed=${LFH_REHEARSAL_SPEED:-0}" --set "robot.dir=$rdir/robot")
      RELABELER_SETS=(--set relabeler.backend=oracle)
      train_here "$rdir" "$experiment.$m"
      rm -f "$rdir/robot/page_url"
      lfh_start robot "$rdir/logs/robot.log" "$bin/lfh-robot-actor" "${common[@]}" --experiment "$experiment.$m" \
        "${METHOD_SETS[@]}" "${user_sets[@]}" --sim-privileged
      for _ in $(seq 1 600); do [ -s "$rdir/robot/page_url" ] && break; lfh_check_alive "$rdir/logs"; sleep 0.5; done
      url="$(cat "$rdir/robot/page_url")"
      lfh_start person "$rdir/logs/person.log" bash -c 'cd tests/npm && exec node person.mjs "$1" "$2" >> "$3"' \
        person "$url" "$(realpath -m "$rdir/robot")" "$(realpath -m "$rdir/person_rewards.jsonl")"
      lfh_follow "$rdir/metrics.jsonl" lfh_metrics_progress "$steps"
      while kill -0 "$learner_pid" 2> /dev/null; do lfh_check_alive "$rdir/logs"; sleep 2; done
      lfh_stop_all
    done
    # The curve: the person's success rate per group (K rollouts) against rollouts, per method.
    tmp=$(mktemp -d)
    methods=(${LFH_METHODS:-grpo lfh})
    source launch_scripts/plot.sh
    for m in "${methods[@]}"; do
      [ -s "$run_dir/$m/metrics.jsonl" ] || continue
      jq -r '[.rollouts, .train_success] | @tsv' "$run_dir/$m/metrics.jsonl" |
        awk -F'\t' '{ s[NR] = $2; t = 0; n = 0; for (i = NR; i > NR - 5 && i > 0; i--) { t += s[i]; n++ } printf "%d\t%.4f\n", $1, t / n }' \
        > "$tmp/$m.curve"
    done
    lfh_plot "$run_dir/rehearsal.png" "lab rehearsal (sim backend, a scripted person): success over the last 5 groups" \
      rollouts "success" curve 1:2 lines
    {
      echo "# Lab rehearsal: $experiment"
      echo
      echo "| method | rollouts | success, all groups | success, last 10 groups |"
      echo "|---|---|---|---|"
      for m in "${methods[@]}"; do
        [ -s "$run_dir/$m/metrics.jsonl" ] || continue
        jq -rs --arg m "$m" '"| \($m) | \(.[-1].rollouts) | \(map(.train_success) | add / length * 1000 | round / 1000) | \(.[-10:] | map(.train_success) | add / length * 1000 | round / 1000) |"' "$run_dir/$m/metrics.jsonl"
      done
    } > "$run_dir/rehearsal.md"
    rm -rf "$tmp"
    cat "$run_dir/rehearsal.md"
    ;;
esac
exit 0
}
