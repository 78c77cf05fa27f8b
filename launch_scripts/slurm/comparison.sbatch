#!/usr/bin/env bash
# The comparison (methods x seeds) as a Slurm job array: array task i runs method
# LFH_METHODS[i / #seeds] with seed LFH_SEEDS[i % #seeds] into RUN_DIR/SUITE/METHOD/seedK
# (run_comparison.sh's layout, so report_comparison.sh and lfh-compare read it), then evaluates
# each of its checkpoints with frozen rollouts (LFH_EVAL_EPISODES per task, 16).
#
#   LFH_METHODS="grpo lfh" LFH_SEEDS="1 2 3 4" sbatch --array=0-7 [--nodes N] \
#     launch_scripts/slurm/comparison.sbatch CONFIG RUN_DIR SUITE
#
# Every task resumes on resubmission (finished runs exit at once; evaluations that exist are
# kept). Submit from the checkout (or set LFH_SRC).
#SBATCH --job-name=lfh-cmp
#SBATCH --signal=B:TERM@120
#SBATCH --output=lfh-cmp-%A_%a.out
#SBATCH --open-mode=append
set -euo pipefail
src="${LFH_SRC:-${SLURM_SUBMIT_DIR:-$(pwd)}}"
[ $# -eq 3 ] || { echo "usage: sbatch --array=0-N comparison.sbatch CONFIG RUN_DIR SUITE" >&2; exit 2; }
config="$1" run_dir="$2" suite="$3"
read -ra methods <<< "${LFH_METHODS:-grpo lfh}"
read -ra seeds <<< "${LFH_SEEDS:-1 2 3 4}"
i="${SLURM_ARRAY_TASK_ID:?comparison.sbatch runs as a job array (sbatch --array=0-N)}"
[ "$i" -lt $(( ${#methods[@]} * ${#seeds[@]} )) ] || { echo "comparison.sbatch: array index $i is past ${#methods[@]} methods x ${#seeds[@]} seeds" >&2; exit 2; }
m="${methods[i / ${#seeds[@]}]}" seed="${seeds[i % ${#seeds[@]}]}"
source "$src/launch_scripts/lib.sh"
lfh_method "$m"  # METHOD_SETS; RELABELER is 0 for GRPO (its relabeler would idle)
rdir="$run_dir/$suite/$m/seed$seed"
name="$(basename "$run_dir").$suite.$m.s$seed"
bin="${LFH_BIN:-$src/build/bin}"
steps=$(lfh_config_get "$config" learner.steps)
if [ "$(lfh_steps_done "$rdir/metrics.jsonl")" -lt "$steps" ]; then
  LFH_RELABELER="$RELABELER" bash "$src/launch_scripts/slurm/run.sh" "$config" "$rdir" --set "experiment=$name" \
    "${METHOD_SETS[@]}" --set "actor.suite=$suite" --set "actor.seed=$seed" --set "learner.seed=$seed"
fi
lfh_eval_checkpoints "$rdir" "$suite" "${LFH_EVAL_EPISODES:-16}" "$rdir/eval" "" "$rdir/logs/eval.log"
