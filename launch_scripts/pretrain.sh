#!/usr/bin/env bash
# The base policy, the analogue of a pretrained VLA: scripted demonstrations of every task of
# the pretraining suite (tasks/suites/pretrain.yaml: every object, direction, verb and relation
# of the grammar), behaviour-cloned into runs/<experiment>/base, then evaluated frozen on the
# pretraining suite and on its held-out compositions (heldout_compose), as
# runs/<experiment>/eval/base_<suite>.json. Each stage is cached; running it again redoes
# nothing that exists.
#
# Usage: launch_scripts/pretrain.sh [experiment] [config]
#   LFH_DEMO_GROUPS (1800: 100 per pretraining task), LFH_EVAL_EPISODES (16 per task),
#   LFH_DOMAIN (the config's domain), LFH_SKIP_INSTALL=1, LFH_BIN (prebuilt binaries), LFH_RUNS (runs/)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
experiment="${1:-base}"
config="${2:-launch_scripts/configs/local.yaml}"
domain="${LFH_DOMAIN:-}"  # empty: the config's transport.domain_id
demo_groups="${LFH_DEMO_GROUPS:-1800}"
eval_episodes="${LFH_EVAL_EPISODES:-16}"

source launch_scripts/lib.sh
lfh_need_config "$config"
lfh_setup "$experiment" "$config" "$domain"
trap lfh_interrupted INT TERM

lfh_record_demos "$run_dir/demos.mcap" pretrain "$demo_groups" --video-every 200 --video-dir "$run_dir/videos/demos"
lfh_sft "$run_dir/demos.mcap" "$run_dir/base"
for suite in pretrain heldout_compose; do
  lfh_eval "$run_dir/base" "$suite" "$eval_episodes" "$run_dir/eval/base_$suite.json" "$run_dir/logs/eval-base-$suite.log" \
    --video-dir "$run_dir/videos/base_$suite"
done
echo "pretrain: done; the base policy is $run_dir/base"
