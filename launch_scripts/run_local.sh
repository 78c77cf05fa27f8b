#!/usr/bin/env bash
# The main job on one machine: installs what is missing, builds, then
#   1. takes the initial policy: LFH_INIT, a checkpoint directory (default data/base_policy, the
#      shipped base policy that launch_scripts/pretrain.sh remakes), or `sft`: scripted
#      demonstrations on the training suite behaviour-cloned into runs/<experiment>/sft (both
#      cached), evaluated on that suite;
#   2. trains GRPO and LfH from it on the held-out suite (the config's actor.suite:
#      heldout_compose_hard in configs/local.yaml) side by side, same seed and rollout budget,
#      each in its own DDS partition with the learner, the relabeler (oracle backend, LfH only)
#      and the actor as separate processes, while the initial policy is evaluated;
#   3. evaluates every saved checkpoint with frozen-policy rollouts;
#   4. writes plots and a summary: success per step, groups kept, final success, the steps for
#      LfH to reach GRPO's final success and the sample-efficiency ratio with its bootstrap range.
# Stages 2-4 are run_comparison.sh with one seed and two runs side by side, so the run folder is
# a comparison's: runs/<experiment>/<suite>/{summary.md,success.png,...} and
# <suite>/<method>/seed<seed>/{metrics.jsonl,checkpoints,eval,videos,...}. Ctrl-C stops every
# process cleanly (the learners checkpoint); running the script again resumes where it stopped.
#
# Usage: launch_scripts/run_local.sh [experiment] [config]
#   LFH_INIT (data/base_policy, or sft), LFH_METHODS ("grpo lfh-dec-fade"; any of
#   run_comparison.sh's method names), LFH_SEEDS ("1"), LFH_PARALLEL (2 runs side by side),
#   LFH_EVAL_EPISODES (24 per task), LFH_DEMO_GROUPS (600; LFH_INIT=sft), LFH_DOMAIN (the config's domain),
#   LFH_SKIP_INSTALL=1 to skip install_deps.sh, LFH_BIN (prebuilt binaries; nothing built),
#   LFH_RUNS (the folder of run folders, runs/).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
experiment="${1:-local}"
config="${2:-launch_scripts/configs/local.yaml}"
domain="${LFH_DOMAIN:-}"  # empty: the config's transport.domain_id
demo_groups="${LFH_DEMO_GROUPS:-600}"
eval_episodes="${LFH_EVAL_EPISODES:-24}"
init_kind="${LFH_INIT:-data/base_policy}"
methods="${LFH_METHODS:-grpo lfh-dec-fade}"

source launch_scripts/lib.sh
# The method names and the initial policy checked before anything is installed, built or run;
# the config's contents (lfh-config, once built) before a run folder is made.
for method in $methods; do lfh_method "$method"; done
lfh_need_config "$config"
if [ "$init_kind" != sft ] && [ ! -f "$init_kind/step_000000/meta.json" ]; then
  echo "run_local: LFH_INIT='$init_kind' is neither 'sft' nor a checkpoint directory (no step_000000/meta.json in it)" >&2
  exit 2
fi
lfh_check_config() {
  heldout=$(lfh_config_get "$1" actor.suite)
  if [ "$heldout" = train ]; then
    echo "run_local: $1: actor.suite is 'train', the demonstrations' suite; the main job trains on a held-out suite" >&2
    exit 2
  fi
}
lfh_setup "$experiment" "$config" "$domain"
trap lfh_interrupted INT TERM

# ---------------------------------------------------------------- 1. the initial policy
init="$init_kind"
if [ "$init_kind" = sft ]; then
  lfh_record_demos "$run_dir/demos.mcap" train "$demo_groups" --video-every 100 --video-dir "$run_dir/videos/demos"
  init="$run_dir/sft"
  lfh_sft "$run_dir/demos.mcap" "$init"
  lfh_eval "$init" train "$eval_episodes" "$run_dir/eval/sft_train.json" "$run_dir/logs/eval-sft-train.log" \
    --video-dir "$run_dir/videos/sft_train"
fi

# ---------------------------------------------------------------- 2-4. RL side by side, evaluations, report
echo "run_local: $methods from $init on '$heldout' (run_comparison.sh, side by side)"
LFH_INIT="$init" LFH_SUITES="$heldout" LFH_METHODS="$methods" LFH_SEEDS="${LFH_SEEDS:-1}" \
  LFH_PARALLEL="${LFH_PARALLEL:-2}" LFH_EVAL_EPISODES="$eval_episodes" LFH_SKIP_INSTALL=1 LFH_BIN="$bin" \
  LFH_DOMAIN="$domain" setsid bash launch_scripts/run_comparison.sh "$experiment" "$config" &
comparison=$!
# The comparison has its own process group: a signal to this launcher (Ctrl-C included) is
# passed on to everything in it as SIGTERM (a script started in the background ignores SIGINT,
# and bash cannot trap a signal ignored at its start), and this launcher waits for it to stop.
trap 'kill -TERM -- "-$comparison" 2>/dev/null || true; wait "$comparison" 2>/dev/null || true; exit 130' INT TERM
rc=0
wait "$comparison" || rc=$?
[ "$rc" -eq 0 ] || exit "$rc"
echo "run_local: done; see $run_dir/$heldout/summary.md"
