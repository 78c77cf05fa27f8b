#!/usr/bin/env bash
# The report of run_comparison.sh for one suite: RUN_DIR/SUITE/summary.md and its plots
# (success.png, success_se.png, groups_kept.png), every figure computed by lfh-compare, which
# states each figure's definition at the top of the summary and prints it.
#   report_comparison.sh RUN_DIR SUITE METHOD...     (lfh-compare from LFH_BIN, else build/bin)
set -euo pipefail
run_dir="$1"
suite="$2"
shift 2
compare="${LFH_BIN:-$(dirname "${BASH_SOURCE[0]}")/../build/bin}/lfh-compare"
[ -x "$compare" ] || { echo "report_comparison: no lfh-compare at $compare (build first, or set LFH_BIN)" >&2; exit 2; }
mkdir -p "$run_dir/$suite"
# Two launchers finishing together report on the same folder: one at a time.
exec {report_lock}>>"$run_dir/$suite/.report.lock"
flock "$report_lock"
exec "$compare" --run-dir "$run_dir" --suite "$suite" --methods "$@"
