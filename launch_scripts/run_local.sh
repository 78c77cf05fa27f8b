#!/usr/bin/env bash
# The main job on one machine: installs what is missing, builds, then runs the plan
# experiments/main_job.yaml with lfh-experiment (runner/): GRPO and LfH-dec-fade from the
# shipped base policy on the config's held-out suite (heldout_compose_hard in configs/local.yaml),
# side by side with the same seed and rollout budget, each in its own DDS partition with the
# learner, the relabeler (oracle backend, LfH only) and the actor as separate processes, while
# the initial policy is evaluated; then every saved checkpoint evaluated with frozen-policy
# rollouts, and the report: runs/<experiment>/<suite>/{summary.md,success.png,...} (lfh-compare:
# success per step, groups kept, final success, the sample-efficiency ratio and its bootstrap).
# Ctrl-C stops every process cleanly (the learners checkpoint); running it again resumes.
#
# Usage: launch_scripts/run_local.sh [experiment] [config] [lfh-experiment run options]
#   options: --set KEY=VALUE on the plan (init=sft, seeds=[1,2,3], methods=[grpo,lfh], lanes=1,
#   eval_episodes=8, settings.learner.steps=20, supervision.restart=true), --runs DIR, --domain D.
#   LFH_SKIP_INSTALL=1 skips install_deps.sh; LFH_BIN=DIR runs prebuilt binaries (nothing built).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source launch_scripts/lib.sh
lfh_launch experiments/main_job.yaml local "$@"
