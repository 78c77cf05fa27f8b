#!/usr/bin/env bash
# The comparison behind the paper's claims: the plan experiments/comparison.yaml (GRPO, LfH and
# the paper's ablations, three seeds each, on the held-out push and position suites, every run
# from one behaviour-cloned policy with the same rollout budget, every checkpoint evaluated),
# run by lfh-experiment after install and build; the report per suite is lfh-compare's
# (runs/<experiment>/<suite>/summary.md). Hours with the defaults; it resumes: a finished run is
# skipped, an interrupted one continues from its newest checkpoint, an evaluation that exists is
# kept. Ctrl-C stops every process cleanly.
#
# Usage: launch_scripts/run_comparison.sh [experiment] [config] [lfh-experiment run options]
#   e.g. --set methods=[grpo,lfh-dec-fade] --set seeds=[1,2] --set suites=[heldout_compose_hard]
#   --set init=data/base_policy --set lanes=2; `lfh-experiment method NAME` explains a method
#   name (experiments/methods.yaml). LFH_SKIP_INSTALL=1, LFH_BIN=DIR as for run_local.sh.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source launch_scripts/lib.sh
lfh_launch experiments/comparison.yaml comparison "$@"
