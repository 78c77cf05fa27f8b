#!/usr/bin/env bash
# The comparison behind the main job's claim: GRPO, LfH and the paper's ablations, several seeds
# each, on one or more suites, every run from the same initial policy with the same rollout
# budget, every saved checkpoint evaluated with frozen-policy rollouts; then mean and spread
# over seeds as plots and a table (launch_scripts/report_comparison.sh).
#
# It takes hours with the defaults. It resumes: a finished run is skipped, an interrupted one
# continues from its newest checkpoint, an evaluation that exists is not redone. Ctrl-C stops
# every process cleanly. build.sh refuses to relink build/ while it runs (a binary relinked as
# the launcher starts it fails to start).
#
# Usage: launch_scripts/run_comparison.sh [experiment] [config]
#   LFH_METHODS  runs to make (default: grpo lfh rephrase-only reward-only random-reward
#                lfh-eta0.5 lfh-all lfh-random). lfh-etaX: threshold selection at eta = X;
#                lfh-all / lfh-random: those group selections. LfH variants chain options:
#                lfh-lamX (a fixed hindsight_lambda X), lfh-dualX (dual_clip X), lfh-autocap, lfh-fade
#                (hindsight that fades as the original groups become informative), with
#                -etaX / -all / -random, e.g. lfh-lam0.5-dual3, lfh-dec-fade. grpo-stdX / lfh-stdX: exploration
#                noise std X instead of the initial checkpoint's (the noise-level ablation);
#                grpo-dualX: GRPO with the same dual clip (like for like with lfh-dualX).
#                ppo, lfh-ppo[-options] (LfH on PPO's critic), grpo-dense; -epN and -lrX
#                (lr0.0001) on any method: the epochs and learning-rate sweeps (lib.sh,
#                lfh_method, has every option).
#   LFH_SEEDS    (default "1 2 3") actor and learner seed; with LFH_INIT=scratch also the init's
#   LFH_SUITES   (default "heldout_push heldout_position"; heldout_task is the harder third)
#   LFH_INIT     sft (demonstrations + behaviour cloning, cached), scratch (lfh-learner init), or
#                a checkpoint directory every run starts from (e.g. pretrain.sh's base policy)
#   LFH_PARALLEL (1) runs side by side: that many workers (this script again, with LFH_WORKER),
#                each taking every LFH_PARALLEL-th run, worker 0 evaluating the initial policy
#                first; this launcher waits for them and writes the reports
#   LFH_EVAL_EPISODES (8 per task), LFH_DEMO_GROUPS (600), LFH_DOMAIN (the config's domain), LFH_SKIP_INSTALL=1,
#   LFH_BIN (prebuilt binaries; nothing built), LFH_RUNS (the folder of run folders, runs/)
# The whole body is one compound command, read before it runs: editing this file during an
# hours-long run cannot change what the run does.
{
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
experiment="${1:-comparison}"
config="${2:-launch_scripts/configs/local.yaml}"
methods="${LFH_METHODS:-grpo lfh rephrase-only reward-only random-reward lfh-eta0.5 lfh-all lfh-random}"
seeds="${LFH_SEEDS:-1 2 3}"
suites="${LFH_SUITES:-heldout_push heldout_position}"
init_kind="${LFH_INIT:-sft}"
eval_episodes="${LFH_EVAL_EPISODES:-8}"
demo_groups="${LFH_DEMO_GROUPS:-600}"
domain="${LFH_DOMAIN:-}"  # empty: the config's transport.domain_id
parallel="${LFH_PARALLEL:-1}"
worker="${LFH_WORKER:-}"  # set in a worker: its index, 0 .. parallel - 1
if ! [[ "$parallel" =~ ^[1-9][0-9]*$ ]]; then
  echo "run_comparison: LFH_PARALLEL='$parallel' is not a whole number of workers (1, 2, ...)" >&2
  exit 2
fi

source launch_scripts/lib.sh
# Every method name checked before anything is installed, built or run; the config's contents
# (lfh-config, once built) before a run folder is made.
for m in $methods; do lfh_method "$m"; done
lfh_need_config "$config"
lfh_check_config() {
  steps=$(lfh_config_get "$1" learner.steps)
  if [ "$steps" -eq 0 ]; then
    echo "run_comparison: $1: learner.steps is 0 (until interrupted); a comparison needs a rollout budget" >&2
    exit 2
  fi
}
lfh_setup "$experiment" "$config" "$domain"
trap lfh_interrupted INT TERM

# init_for SEED: sets `init` to the initial checkpoint of that seed's runs (one SFT for all, or
# one untrained network per seed), made when missing.
init_for() {
  if [ -d "$init_kind" ]; then
    init="$init_kind"
  elif [ "$init_kind" = sft ]; then
    lfh_record_demos "$run_dir/demos.mcap" train "$demo_groups"
    lfh_sft "$run_dir/demos.mcap" "$run_dir/init"
    init="$run_dir/init"
  else
    local first_suite="${suites%% *}"
    lfh_record_demos "$run_dir/scene.mcap" "$first_suite" 1
    if [ ! -f "$run_dir/init_seed$1/step_000000/meta.json" ]; then
      "$bin/lfh-learner" "${common[@]}" --experiment "$experiment" init --scene-from "$run_dir/scene.mcap" \
        --seed "$1" --out "$run_dir/init_seed$1" --log-file "$run_dir/logs/init.log"
    fi
    init="$run_dir/init_seed$1"
  fi
}

# eval_init SEED SUITE: the initial policy's evaluation on SUITE (once for every seed but from scratch).
eval_init() {
  local out="$run_dir/$2/eval/init_seed$1.json"
  [ "$init_kind" != scratch ] && out="$run_dir/$2/eval/init.json"
  lfh_eval "$init" "$2" "$eval_episodes" "$out" "$run_dir/logs/eval-init.log"
}

total=0
for suite in $suites; do for seed in $seeds; do for m in $methods; do total=$((total + 1)); done; done; done

# run_side_by_side: the initial checkpoints made here first (the workers share them), then the
# workers, each in its own process group so that a signal passed on (SIGTERM: a background
# script ignores SIGINT) reaches everything it runs, as Ctrl-C does; worker 0 evaluates the
# initial policy while the others train. A worker that failed is named in `failed`.
run_side_by_side() {
  [ "$parallel" -le "$total" ] || parallel=$total
  for seed in $seeds; do init_for "$seed"; done
  kids=()
  stop_workers() {
    echo "run_comparison: interrupted, stopping every process (the learners checkpoint)"
    local k
    for k in "${kids[@]}"; do kill -TERM -- "-$k" 2>/dev/null || true; done
    wait "${kids[@]}" 2>/dev/null || true
    exit 130
  }
  trap stop_workers INT TERM
  echo "run_comparison: $total run(s), $parallel side by side"
  # Two learners on two cores: one torch thread each unless set.
  export LFH_TORCH_THREADS="${LFH_TORCH_THREADS:-1}"
  local w
  for ((w = 0; w < parallel; w++)); do
    LFH_WORKER=$w LFH_PARALLEL=$parallel LFH_SKIP_INSTALL=1 LFH_BIN="$bin" \
      setsid bash "$here/launch_scripts/run_comparison.sh" "$experiment" "$config" &
    kids+=($!)
  done
  for w in "${!kids[@]}"; do wait "${kids[$w]}" || failed+=("worker $w (code $?)"); done
  trap lfh_interrupted INT TERM
}

# run_in_turn: every run one after the other (in a worker: every parallel-th of them), each
# suite's report refreshed as its runs finish.
run_in_turn() {
  local n=0 seed suite m rdir
  for seed in $seeds; do
    init_for "$seed"
    for suite in $suites; do
      [ "${worker:-0}" != 0 ] || eval_init "$seed" "$suite"
      for m in $methods; do
        n=$((n + 1))
        [ -z "$worker" ] || [ $(((n - 1) % parallel)) -eq "$worker" ] || continue
        rdir="$run_dir/$suite/$m/seed$seed"
        echo "run_comparison: [$n/$total] $suite / $m / seed $seed"
        lfh_method "$m"
        RUN_SETS=(--set "actor.suite=$suite" --set "actor.seed=$seed" --set "learner.seed=$seed")
        lfh_train_run "$suite/$m/seed$seed" "$rdir" "$experiment.$suite.$m.s$seed" "$init" "$steps" "$rdir/logs"
        lfh_eval_checkpoints "$rdir" "$suite" "$eval_episodes" "$rdir/eval" "" "$rdir/logs/eval.log"
      done
      [ -n "$worker" ] || launch_scripts/report_comparison.sh "$run_dir" "$suite" $methods > /dev/null
    done
  done
}

failed=()
if [ -z "$worker" ] && [ "$parallel" -gt 1 ] && [ "$total" -gt 1 ]; then
  run_side_by_side
else
  run_in_turn
fi
[ -z "$worker" ] || exit 0  # the launcher that started the workers reports
for suite in $suites; do launch_scripts/report_comparison.sh "$run_dir" "$suite" $methods; done
if [ "${#failed[@]}" -gt 0 ]; then
  echo "run_comparison: ${failed[*]} failed (their runs resume when this is started again); see $run_dir/<suite>/summary.md for the rest" >&2
  exit 1
fi
echo "run_comparison: done; see $run_dir/<suite>/summary.md"
exit 0
}
