#!/usr/bin/env bash
# The base policy, the analogue of a pretrained VLA: the plan experiments/pretrain.yaml —
# scripted demonstrations of every task of the pretraining suite (tasks/suites/pretrain.yaml:
# every object, direction, verb and relation of the grammar), behaviour-cloned into
# runs/<experiment>/sft, evaluated frozen on the pretraining suite (eval/sft_pretrain.json) and
# on its held-out compositions (heldout_compose/eval/init.json). Each stage is kept; running it
# again redoes nothing that exists.
#
# Usage: launch_scripts/pretrain.sh [experiment] [config] [lfh-experiment run options]
#   e.g. --set demos.groups=1800 --set eval_episodes=16. LFH_SKIP_INSTALL=1, LFH_BIN=DIR as for run_local.sh.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source launch_scripts/lib.sh
lfh_launch experiments/pretrain.yaml base "$@"
