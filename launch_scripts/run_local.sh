#!/usr/bin/env bash
# The main job on one machine: installs what is missing, builds, then
#   1. records scripted demonstrations on the training suite (cached),
#   2. behaviour-clones them into the SFT checkpoint (cached),
#   3. trains GRPO and then LfH from that checkpoint on the held-out suite (the config's
#      actor.suite: heldout_push in configs/local.yaml), same seed and
#      rollout budget, each in its own DDS partition <experiment>.<method>, with the learner,
#      the relabeler (oracle backend, LfH only) and the actor as separate processes,
#   4. evaluates the initial and the saved checkpoints with frozen-policy rollouts,
#   5. writes plots, videos and a summary table (launch_scripts/report.sh).
# Everything lands in runs/<experiment>/. Ctrl-C stops every process cleanly (the learner
# checkpoints); running the script again resumes where it stopped.
#
# Usage: launch_scripts/run_local.sh [experiment] [config]
#   LFH_DOMAIN (0), LFH_DEMO_GROUPS (600), LFH_EVAL_EPISODES (8 per task), LFH_METHODS ("grpo lfh";
#   any of run_comparison.sh's method names),
#   LFH_SKIP_INSTALL=1 to skip install_deps.sh, LFH_BIN (prebuilt binaries; nothing built),
#   LFH_RUNS (the folder of run folders, runs/).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
experiment="${1:-local}"
config="${2:-launch_scripts/configs/local.yaml}"
domain="${LFH_DOMAIN:-0}"
demo_groups="${LFH_DEMO_GROUPS:-600}"
eval_episodes="${LFH_EVAL_EPISODES:-8}"
methods="${LFH_METHODS:-grpo lfh}"

source launch_scripts/lib.sh
# The method names checked before anything is installed, built or run; the config's contents
# (lfh-config, once built) before a run folder is made.
for method in $methods; do lfh_method "$method"; done
lfh_need_config "$config"
lfh_check_config() {
  heldout=$(lfh_config_get "$1" actor.suite)
  if [ "$heldout" = train ]; then
    echo "run_local: $1: actor.suite is 'train', the demonstrations' suite; the main job trains on a held-out suite" >&2
    exit 2
  fi
  steps=$(lfh_config_get "$1" learner.steps)
}
lfh_setup "$experiment" "$config" "$domain"
trap lfh_interrupted INT TERM

# ---------------------------------------------------------------- 1. demonstrations
lfh_record_demos "$run_dir/demos.mcap" train "$demo_groups" --video-every 100 --video-dir "$run_dir/videos/demos"

# ---------------------------------------------------------------- 2. SFT
sft="$run_dir/sft"
lfh_sft "$run_dir/demos.mcap" "$sft"
for suite in train "$heldout"; do
  lfh_eval "$sft" "$suite" "$eval_episodes" "$run_dir/eval/sft_$suite.json" "$run_dir/logs/eval-sft-$suite.log" \
    --video-dir "$run_dir/videos/sft_$suite"
done

# ---------------------------------------------------------------- 3. RL, one method at a time
for method in $methods; do
  lfh_method "$method"
  RUN_SETS=()
  lfh_train_run "$method" "$run_dir/$method" "$experiment.$method" "$sft" "$steps" "$run_dir/logs/$method"
done

# ---------------------------------------------------------------- 4. frozen evaluations
for method in $methods; do
  lfh_eval_checkpoints "$run_dir/$method" "$heldout" "$eval_episodes" "$run_dir/eval" "${method}_" \
    "$run_dir/logs/eval-$method.log"
done

# ---------------------------------------------------------------- 5. report
launch_scripts/report.sh "$run_dir" $methods
echo "run_local: done; see $run_dir/summary.md"
