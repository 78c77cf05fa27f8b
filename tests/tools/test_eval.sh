#!/usr/bin/env bash
# lfh-eval, the frozen-policy evaluation every reported success comes from: on an untrained
# 16 px network it writes one JSON whose counts add up, the same twice (mean action: no noise),
# and bad input is refused naming what was wrong, with no result file left behind.
# Usage: test_eval.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
export OMP_NUM_THREADS=1 LP_NUM_THREADS=1

cfg="$src/launch_scripts/configs/close_start.yaml"  # 16 px policy frames
"$bin/lfh-learner" --config "$cfg" --experiment evaltest init --scene-from "$src/tests/data/heldout_noisy_demos.mcap" \
  --seed 3 --out "$dir/init" 2> "$dir/init.log" || fail "lfh-learner init: $(tail -3 "$dir/init.log")"
ev() { "$bin/lfh-eval" --checkpoint "$dir/init" --suite close_start --episodes 2 "$@" 2>> "$dir/eval.log"; }

ev --out "$dir/a.json" > /dev/null || fail "lfh-eval: $(tail -3 "$dir/eval.log")"
jq -e '.suite == "close_start" and (.result.tasks | length) == 4 and .result.episodes == 8
       and ([.result.tasks[].episodes] | add) == 8
       and ([.result.tasks[].successes] | add) as $s | .result.success_rate == $s / 8
       and ([.result.tasks[] | .success_rate == .successes / .episodes] | all)' "$dir/a.json" > /dev/null ||
  fail "result does not add up: $(cat "$dir/a.json")"
ev --out "$dir/b.json" > /dev/null
cmp -s <(jq -S .result "$dir/a.json") <(jq -S .result "$dir/b.json") || fail "two mean-action evaluations differ"

# From held-out initial states: the ones after the suite's initial_states, which actors train
# below; the default is the suite's own, said so in the result.
n=$(sed -n 's/^initial_states: *\([0-9]*\).*/\1/p' "$src/tasks/suites/close_start.yaml")
jq -e --argjson n "$n" '.states == "training" and .initial_states == {first: 0, last: 1, trained_below: $n}' \
  "$dir/a.json" > /dev/null || fail "training states: $(jq -c '{states, initial_states}' "$dir/a.json")"
ev --states held-out --out "$dir/h.json" > /dev/null || fail "lfh-eval --states held-out: $(tail -3 "$dir/eval.log")"
jq -e --argjson n "$n" '.states == "held-out" and .initial_states == {first: $n, last: ($n + 1), trained_below: $n}
       and .result.episodes == 8' "$dir/h.json" > /dev/null || fail "held-out states: $(jq -c '{states, initial_states}' "$dir/h.json")"

# Refusals: each names what was wrong; none leaves a result.
refused() {  # refused WHAT ARGS...
  local what="$1"
  shift
  rm -f "$dir/bad.json"
  "$bin/lfh-eval" "$@" --out "$dir/bad.json" > /dev/null 2> "$dir/err" && fail "accepted: $*"
  grep -q -- "$what" "$dir/err" || fail "refusal of '$*' does not name '$what': $(cat "$dir/err")"
  [ ! -e "$dir/bad.json" ] || fail "a result was written for: $*"
}
refused "no_such_suite" --checkpoint "$dir/init" --suite no_such_suite --episodes 1
refused "$dir/missing" --checkpoint "$dir/missing" --suite close_start --episodes 1
refused "--suite" --checkpoint "$dir/init" --episodes 1
refused "--episodes" --checkpoint "$dir/init" --suite close_start --episodes 0
refused "--states" --checkpoint "$dir/init" --suite close_start --episodes 1 --states all
echo "test_eval: passed"
