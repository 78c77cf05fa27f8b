#!/usr/bin/env bash
# launch_scripts/report_comparison.sh on a made-up comparison whose numbers are known: final
# success per seed (mean of the last two evaluations), the spread over seeds, groups kept, the
# share of relabels that name a goal of the suite, the hindsight ratio's quantiles, each method's
# GRPO reference (like for like in dual clip and noise), the step its final is reached, the
# ratio, the per-task table, and the plots.
# With the build's lfh-compare, the statistics section too: paired differences per seed and the
# ratio from its own rule (the last 3 evaluations).
# Usage: test_report.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src="$1"
export LFH_BIN="$2"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }

# Two of heldout_push's tasks (the report reads the suite's instructions from tasks/suites/).
suite=heldout_push
a=push_red_left b=push_blue_fwd
sdir="$dir/cmp/$suite"
evaluation() {  # evaluation OUT RATE_A RATE_B (10 episodes per task)
  mkdir -p "$(dirname "$1")"
  jq -n --argjson a "$2" --argjson b "$3" --arg ta "$a" --arg tb "$b" '{suite: "heldout_push",
    result: {success_rate: (($a + $b) / 2), episodes: 20,
             tasks: {($ta): {success_rate: $a, successes: ($a * 10 | round), episodes: 10},
                     ($tb): {success_rate: $b, successes: ($b * 10 | round), episodes: 10}}}}' > "$1"
}
metrics() {  # metrics OUT KEPT LABEL...: 10 steps of 32 rollouts, the labels on step 1; with
             # labels, step s has a hindsight group and r~ quantiles 0.1 s / 0.2 s / 0.3 s
  local out="$1" kept="$2"
  shift 2
  mkdir -p "$(dirname "$out")"
  local labels
  labels=$(printf '%s\n' "$@" | jq -R '{instruction: "x", hindsight: ., achieved: 1}' | jq -s -c .)
  [ $# -gt 0 ] || labels='[]'
  for s in $(seq 1 10); do
    jq -n -c --argjson s "$s" --argjson k "$kept" --argjson h "$labels" \
      '{step: $s, rollouts: (32 * $s), groups_kept: $k, hindsight: (if $s == 1 then $h else [] end)}
       + (if ($h | length) > 0 then {groups_hindsight: 1, ratio_hindsight_q: [0.1 * $s, 0.2 * $s, 0.3 * $s]}
          else {groups_hindsight: 0, ratio_hindsight_q: [0, 0, 0]} end)'
  done > "$out"
}
evaluation "$sdir/eval/init.json" 0 0.1
# GRPO: seed 1's last two evaluations 0.2 and 0.2, seed 2's 0.1 and 0.5 -> final 0.25 +- 0.071;
# the mean curve is 0.15 at step 5 and 0.35 at step 10 (area 0.25): GRPO reaches 0.25 at 10.
metrics "$sdir/grpo/seed1/metrics.jsonl" 0.25
metrics "$sdir/grpo/seed2/metrics.jsonl" 0.75
evaluation "$sdir/grpo/seed1/eval/step_000005.json" 0.2 0.2
evaluation "$sdir/grpo/seed1/eval/step_000010.json" 0.2 0.2
evaluation "$sdir/grpo/seed2/eval/step_000005.json" 0.1 0.1
evaluation "$sdir/grpo/seed2/eval/step_000010.json" 0.5 0.5
# LfH: both seeds 0.4 at steps 5 and 10 -> final 0.4 +- 0, reaches 0.25 at step 5: ratio 2;
# two of its four relabels name a goal of the suite (case and spacing aside); r~ quantiles, the
# median over its 20 hindsight steps, are step 6's.
metrics "$sdir/lfh/seed1/metrics.jsonl" 0.5 "push the red cube left" "push the red cube forward" "PUSH THE BLUE CUBE FORWARD"
metrics "$sdir/lfh/seed2/metrics.jsonl" 1.0 "pick up the bowl"
for s in 1 2; do
  evaluation "$sdir/lfh/seed$s/eval/step_000005.json" 0.8 0
  evaluation "$sdir/lfh/seed$s/eval/step_000010.json" 0.6 0.2
done

"$src/launch_scripts/report_comparison.sh" "$dir/cmp" "$suite" grpo lfh > "$dir/out.md" 2> "$dir/err" ||
  fail "report_comparison failed: $(cat "$dir/err")"
[ "$(cat "$dir/out.md")" = "$(cat "$sdir/summary.md")" ] || fail "stdout is not summary.md"
row() { grep -m1 "^| $1 |" "$dir/out.md" || fail "no row for $1 in: $(cat "$dir/out.md")"; }
[ "$(row grpo)" = "| grpo | 2 | 10 | 0.250 ± 0.071 | 0.250 | 0.50 | - | - | grpo | 10 | 1.00 |" ] || fail "grpo row: $(row grpo)"
[ "$(row lfh)" = "| lfh | 2 | 10 | 0.400 ± 0.000 | 0.400 | 0.75 | 2/4 (50 %) | 0.60 / 1.20 / 1.80 | grpo | 5 | 2.00 |" ] ||
  fail "lfh row: $(row lfh)"
grep -qx "grpo's final success 0.2500, first reached by its mean curve at step 10." "$dir/out.md" ||
  fail "reference line: $(cat "$dir/out.md")"
grep -q "Initial policy on .*: 0.050" "$dir/out.md" || fail "initial level: $(head -3 "$dir/out.md")"
# Per task at the last evaluation (columns in task-name order: push_blue_fwd, push_red_left):
# GRPO (0.2 + 0.5) / 2 on both, LfH 0.2 and 0.6.
grep -qx "| method | push_blue_fwd | push_red_left |" "$dir/out.md" || fail "per-task header: $(cat "$dir/out.md")"
grep -qx "| grpo | 0.35 | 0.35 |" "$dir/out.md" || fail "grpo per task: $(grep '^| grpo |' "$dir/out.md" | tail -1)"
grep -qx "| lfh | 0.2 | 0.6 |" "$dir/out.md" || fail "lfh per task: $(grep '^| lfh |' "$dir/out.md" | tail -1)"
# The statistics (lfh-compare): GRPO's finals 0.2 and 0.3, LfH's 0.4 and 0.4: per-seed
# differences +0.2 and +0.1; GRPO's target 0.25 is reached by its mean curve at 10, LfH's at 5.
grep -q "^## Statistics (lfh-compare)" "$dir/out.md" || fail "no statistics section: $(cat "$dir/out.md")"
stats=$(grep -m1 "^| lfh | 2 | 0.400 ± 0.000 |" "$dir/out.md") || fail "lfh statistics row: $(grep '^| lfh |' "$dir/out.md")"
[[ "$stats" == *"+0.150 ± 0.050"* && "$stats" == *"s1: +0.200, s2: +0.100"* && "$stats" == *"2.00 (10 / 5)"* ]] ||
  fail "lfh statistics: $stats"
grep -q "^| grpo | 2 | 0.250 ± 0.050 | 14/40" "$dir/out.md" || fail "grpo statistics row: $(grep '^| grpo |' "$dir/out.md")"
for png in success groups_kept success_se; do
  [ "$(head -c 4 "$sdir/$png.png" 2>/dev/null | tail -c 3)" = PNG ] || fail "no $png.png"
done
# Finished runs only: no in-progress remark; a method whose runs stop at step 5 brings it.
! grep -q "still in progress" "$dir/out.md" || fail "finished runs reported as in progress"
# lfh-dual3 (one seed, at step 5 only: 0.3) is measured against grpo-dual3 (0.1 at 5, 0.3 at 10:
# final 0.2, reached at 10) when that is in the report, else against grpo; lfh-std0.5 against
# grpo, as grpo-std0.5 is not in the report.
metrics "$sdir/lfh-dual3/seed1/metrics.jsonl" 0.5
evaluation "$sdir/lfh-dual3/seed1/eval/step_000005.json" 0.3 0.3
metrics "$sdir/lfh-dual3/seed2/metrics.jsonl" 0.5    # just started: no evaluation yet, not a seed yet
metrics "$sdir/grpo-dual3/seed1/metrics.jsonl" 0.25
evaluation "$sdir/grpo-dual3/seed1/eval/step_000005.json" 0.1 0.1
evaluation "$sdir/grpo-dual3/seed1/eval/step_000010.json" 0.3 0.3
metrics "$sdir/lfh-std0.5/seed1/metrics.jsonl" 0.5
evaluation "$sdir/lfh-std0.5/seed1/eval/step_000005.json" 0.3 0.3
evaluation "$sdir/lfh-std0.5/seed1/eval/step_000010.json" 0.3 0.3
"$src/launch_scripts/report_comparison.sh" "$dir/cmp" "$suite" grpo lfh lfh-dual3 grpo-dual3 lfh-std0.5 > "$dir/out2.md" 2> "$dir/err"
row2() { grep -m1 "^| $1 |" "$dir/out2.md" | cut -d'|' -f"$2" | sed 's/^ *//; s/ *$//'; }
[ "$(row2 lfh-dual3 3)/$(row2 lfh-dual3 4)" = 1/5 ] || fail "partial method: $(grep '^| lfh-dual3 |' "$dir/out2.md")"
[ "$(row2 lfh-dual3 10)/$(row2 lfh-dual3 11)/$(row2 lfh-dual3 12)" = "grpo-dual3/5/2.00" ] ||
  fail "lfh-dual3 against its reference: $(grep '^| lfh-dual3 |' "$dir/out2.md")"
[ "$(row2 grpo-dual3 10)/$(row2 grpo-dual3 11)" = "grpo-dual3/10" ] || fail "grpo-dual3: $(grep '^| grpo-dual3 |' "$dir/out2.md")"
[ "$(row2 lfh-std0.5 10)/$(row2 lfh-std0.5 11)/$(row2 lfh-std0.5 12)" = "grpo/5/2.00" ] ||
  fail "lfh-std0.5 against grpo: $(grep '^| lfh-std0.5 |' "$dir/out2.md")"
grep -qx "grpo-dual3's final success 0.2000, first reached by its mean curve at step 10." "$dir/out2.md" ||
  fail "grpo-dual3 reference line: $(cat "$dir/out2.md")"
grep -q "Runs still in progress" "$dir/out2.md" || fail "runs in progress not said: $(cat "$dir/out2.md")"
# Without grpo-dual3 in the report (its files left in plots/), lfh-dual3 falls back to grpo.
"$src/launch_scripts/report_comparison.sh" "$dir/cmp" "$suite" grpo lfh-dual3 > "$dir/out3.md" 2> "$dir/err"
[ "$(grep -m1 '^| lfh-dual3 |' "$dir/out3.md" | cut -d'|' -f10 | tr -d ' ')" = grpo ] ||
  fail "lfh-dual3 without grpo-dual3: $(grep '^| lfh-dual3 |' "$dir/out3.md")"
echo "test_report: passed"
