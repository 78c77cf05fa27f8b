#!/usr/bin/env bash
# launch_scripts/report_comparison.sh (lfh-compare, the one engine of every figure) on a made-up
# comparison whose numbers are known: the headline, the definitions stated once, final success
# per seed (the mean of its last 3 evaluations), mean ± SE over seeds (one seed says so), groups
# kept, the area, paired differences, each method's GRPO reference (like for like in dual clip
# and noise), the ratio, the share of relabels that name a goal of the suite, the hindsight
# ratio's quantiles, the per-task table, what the relabels reach, runs in progress, the plots,
# and retention (the pretrained goals evaluated beside every checkpoint) in the headline and its table.
# Usage: test_report.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src="$1"
export LFH_BIN="$2"
dir="$(mktemp -d)"
trap '[ -n "${KEEP:-}" ] || rm -rf "$dir"' EXIT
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
# GRPO: finals 0.2 and 0.3 (two evaluations each, both of the last 3) -> 0.250 ± 0.050; its
# seed-mean curve 0.15, 0.35 (area 0.25) reaches 0.25 at step 10. LfH: 0.4 and 0.4, reaching
# 0.25 at step 5: ratio 10 / 5; per-seed differences +0.2 and +0.1.
[ "$(row grpo)" = "| grpo | 2 | 0.250 ± 0.050 | 0.250 | 0.50 | grpo | - | - | - | - | - |" ] || fail "grpo row: $(row grpo)"
lfh=$(row lfh)
[[ "$lfh" == "| lfh | 2 | 0.400 ± 0.000 | 0.400 | 0.75 | grpo | +0.150 ± 0.050 ["* ]] || fail "lfh row: $lfh"
[[ "$lfh" == *"| s1: +0.200, s2: +0.100 | 2.00 (10 / 5) ["* ]] || fail "lfh paired and ratio: $lfh"
# Two of LfH's four relabels name a goal of the suite (parsed: case aside); the r~ quantiles,
# medians over its 20 hindsight steps, are step 6's.
[[ "$lfh" == *"| 2/4 (50 %) | 0.60 / 1.20 / 1.80 |" ]] || fail "lfh relabels and r~: $lfh"
grep -q "^\*\*Headline\*\*: lfh against grpo, 2 seed(s): sample-efficiency ratio 2.00 (10 / 5) \[" "$dir/out.md" ||
  fail "headline: $(grep -m1 Headline "$dir/out.md")"
grep -q "final success 0.400 ± 0.000 against 0.250 ± 0.050 (paired Δ +0.150 ± 0.050 .*, 2 of 2 seeds above)" "$dir/out.md" ||
  fail "headline figures: $(grep -m1 Headline "$dir/out.md")"
grep -q "^- A run's final success: the mean of its last 3 evaluations after step 0" "$dir/out.md" ||
  fail "the definitions are not stated: $(head -20 "$dir/out.md")"
grep -qx "grpo's final success 0.2500, first reached by its seed-mean curve at step 10." "$dir/out.md" ||
  fail "reference line: $(cat "$dir/out.md")"
grep -q "Initial policy on heldout_push: 0.050 (1/20 episodes)" "$dir/out.md" || fail "initial level: $(head -3 "$dir/out.md")"
# Per task at the last evaluation, in the suite's order (push_red_left first, push_blue_fwd last).
grep -qx "| initial policy | 0.000 | - | - | - | - | 0.100 |" "$dir/out.md" || fail "initial per task: $(grep '^| initial' "$dir/out.md")"
grep -qx "| grpo | 0.350 | - | - | - | - | 0.350 |" "$dir/out.md" || fail "grpo per task: $(grep '^| grpo |' "$dir/out.md" | sed -n 2p)"
grep -qx "| lfh | 0.600 | - | - | - | - | 0.200 |" "$dir/out.md" || fail "lfh per task: $(grep '^| lfh |' "$dir/out.md" | sed -n 2p)"
# What the relabels reach: red left and blue forward named (+0.350 over the initial 0.05); red
# right, red back (verb + object) and green forward (verb + relation) share two parts; green back one.
grep -q "^| lfh | 4 | - | push_red_left, push_blue_fwd | +0.350 | push_red_right, push_red_back, push_green_fwd | not evaluated | push_green_back | not evaluated |" "$dir/out.md" ||
  fail "what the relabels reach: $(grep '^| lfh | 4' "$dir/out.md")"
for png in success groups_kept success_se; do
  [ "$(head -c 4 "$sdir/$png.png" 2>/dev/null | tail -c 3)" = PNG ] || fail "no $png.png"
done
! grep -q "not yet evaluated" "$dir/out.md" || fail "finished runs reported as in progress"

# lfh-dual3 (0.3 at steps 5 and 10) is measured against grpo-dual3 (0.1 and 0.3: final 0.2,
# reached at 10) when that is in the report, else against grpo; lfh-std0.5 against grpo, as
# grpo-std0.5 is not in the report. lfh-ep4's one run, evaluated at step 5 only, is in progress;
# lfh-dual3's second seed has metrics but no evaluation: not a seed yet.
metrics "$sdir/lfh-dual3/seed1/metrics.jsonl" 0.5
evaluation "$sdir/lfh-dual3/seed1/eval/step_000005.json" 0.3 0.3
evaluation "$sdir/lfh-dual3/seed1/eval/step_000010.json" 0.3 0.3
metrics "$sdir/lfh-dual3/seed2/metrics.jsonl" 0.5
metrics "$sdir/grpo-dual3/seed1/metrics.jsonl" 0.25
evaluation "$sdir/grpo-dual3/seed1/eval/step_000005.json" 0.1 0.1
evaluation "$sdir/grpo-dual3/seed1/eval/step_000010.json" 0.3 0.3
metrics "$sdir/lfh-std0.5/seed1/metrics.jsonl" 0.5
evaluation "$sdir/lfh-std0.5/seed1/eval/step_000005.json" 0.3 0.3
evaluation "$sdir/lfh-std0.5/seed1/eval/step_000010.json" 0.3 0.3
metrics "$sdir/lfh-ep4/seed1/metrics.jsonl" 0.5
evaluation "$sdir/lfh-ep4/seed1/eval/step_000005.json" 0.3 0.3
"$src/launch_scripts/report_comparison.sh" "$dir/cmp" "$suite" grpo lfh lfh-dual3 grpo-dual3 lfh-std0.5 lfh-ep4 > "$dir/out2.md" 2> "$dir/err" ||
  fail "second report failed: $(cat "$dir/err")"
cell() { grep -m1 "^| $1 |" "$dir/out2.md" | cut -d'|' -f"$2" | sed 's/^ *//; s/ *$//'; }
[ "$(cell lfh-dual3 4)" = "0.300 (1 seed)" ] || fail "one seed's final: $(grep -m1 '^| lfh-dual3 |' "$dir/out2.md")"
[[ "$(cell lfh-dual3 7)/$(cell lfh-dual3 10)" == "grpo-dual3/2.00 (10 / 5) ["* ]] ||
  fail "lfh-dual3 against its reference: $(grep -m1 '^| lfh-dual3 |' "$dir/out2.md")"
[ "$(cell lfh-dual3 8)" = "+0.100 (1 seed)" ] || fail "one seed's paired Δ: $(cell lfh-dual3 8)"
[ "$(cell grpo-dual3 7)" = grpo-dual3 ] || fail "grpo-dual3: $(grep -m1 '^| grpo-dual3 |' "$dir/out2.md")"
[ "$(cell lfh-std0.5 7)" = grpo ] || fail "lfh-std0.5 against grpo: $(grep -m1 '^| lfh-std0.5 |' "$dir/out2.md")"
grep -qx "grpo-dual3's final success 0.2000, first reached by its seed-mean curve at step 10." "$dir/out2.md" ||
  fail "grpo-dual3 reference line: $(cat "$dir/out2.md")"
grep -q "^1 run(s) not yet evaluated at step 10" "$dir/out2.md" || fail "runs in progress not said: $(cat "$dir/out2.md")"
! grep -q "^| lfh-ep4 | 1 |" "$dir/out2.md" || fail "a run in progress is in the final table"
# Without grpo-dual3 in the report, lfh-dual3 falls back to grpo.
"$src/launch_scripts/report_comparison.sh" "$dir/cmp" "$suite" grpo lfh-dual3 > "$dir/out3.md" 2> "$dir/err"
[ "$(grep -m1 '^| lfh-dual3 |' "$dir/out3.md" | cut -d'|' -f7 | tr -d ' ')" = grpo ] ||
  fail "lfh-dual3 without grpo-dual3: $(grep '^| lfh-dual3 |' "$dir/out3.md")"
! grep -q "Retention" "$dir/out.md" || fail "a retention section without retention evaluations"

# Retention: two pretrained goals evaluated beside every checkpoint (RUN/eval/retain/). Initial
# 18/20; GRPO's runs end 0.8 and 0.7 (0.750 ± 0.050, −0.150), LfH's 0.2 and 0.2 (−0.700), paired
# against GRPO −0.6 and −0.5.
retain() {  # retain OUT RATE_PICK_GREEN RATE_PUSH_BLUE_FWD
  mkdir -p "$(dirname "$1")"
  jq -n --argjson a "$2" --argjson b "$3" '{suite: "retain", result: {success_rate: (($a + $b) / 2), episodes: 20,
    tasks: {pick_green: {successes: ($a * 10 | round), episodes: 10}, push_blue_fwd: {successes: ($b * 10 | round), episodes: 10}}}}' > "$1"
}
retain "$sdir/eval/retain/init.json" 0.8 1.0
retain "$sdir/grpo/seed1/eval/retain/step_000005.json" 0.8 1.0
retain "$sdir/grpo/seed1/eval/retain/step_000010.json" 0.6 0.8
retain "$sdir/grpo/seed2/eval/retain/step_000005.json" 0.8 0.8
retain "$sdir/grpo/seed2/eval/retain/step_000010.json" 0.6 0.6
for s in 1 2; do
  retain "$sdir/lfh/seed$s/eval/retain/step_000005.json" 0.2 0.4
  retain "$sdir/lfh/seed$s/eval/retain/step_000010.json" 0 0.2
done
"$src/launch_scripts/report_comparison.sh" "$dir/cmp" "$suite" grpo lfh > "$dir/out4.md" 2> "$dir/err" ||
  fail "the report with retention failed: $(cat "$dir/err")"
grep -q "Retention on retain (pretrained goals): lfh 0.200 ± 0.000 against grpo 0.750 ± 0.050, the initial policy 0.900." \
  "$dir/out4.md" || fail "no retention in the headline: $(grep -m1 Headline "$dir/out4.md")"
grep -q "^Retention on retain .*Initial policy 0.900 (18/20):" "$dir/out4.md" || fail "retention table head: $(grep -m1 '^Retention' "$dir/out4.md")"
grep -qx "| method | seeds | final retention | Δ vs initial | paired Δ vs reference | pick_green | push_blue_fwd |" "$dir/out4.md" ||
  fail "retention columns: $(grep -m1 'final retention' "$dir/out4.md")"
grep -qx "| grpo | 2 | 0.750 ± 0.050 | -0.150 | - | 0.600 | 0.700 |" "$dir/out4.md" || fail "grpo retention: $(grep '^| grpo | 2 | 0.750' "$dir/out4.md")"
grep -q "^| lfh | 2 | 0.200 ± 0.000 | -0.700 | -0.550 ± 0.050 \[.*\] | 0.000 | 0.200 |$" "$dir/out4.md" ||
  fail "lfh retention: $(grep '^| lfh | 2 | 0.200' "$dir/out4.md")"
# The suite's own figures are unchanged by it.
[ "$(row grpo)" = "$(grep -m1 '^| grpo |' "$dir/out4.md")" ] || fail "retention changed the main table"

# Seed 2's runs were trained by two builds: left out of every pairing (the paired Δ, the ratio's
# bootstrap, retention's), and said; seed 1's pair is of one build.
for m in grpo lfh; do echo '{"build": "00000000000000aa"}' > "$sdir/$m/seed1/build.json"; done
echo '{"build": "00000000000000aa"}' > "$sdir/grpo/seed2/build.json"
echo '{"build": "00000000000000bb"}' > "$sdir/lfh/seed2/build.json"
"$src/launch_scripts/report_comparison.sh" "$dir/cmp" "$suite" grpo lfh > "$dir/out5.md" 2> "$dir/err" ||
  fail "the report with builds failed: $(cat "$dir/err")"
grep -qx "lfh: not paired with grpo where the two runs of a seed were trained by different builds (a seed does not reproduce across builds): s2 (build 00000000000000bb / 00000000000000aa)." "$dir/out5.md" ||
  fail "the unpaired seed is not said: $(cat "$dir/out5.md")"
[[ "$(grep -m1 '^| lfh |' "$dir/out5.md")" == *"| +0.200 (1 seed) | s1: +0.200 |"* ]] || fail "lfh paired over builds: $(grep -m1 '^| lfh |' "$dir/out5.md")"
grep -q "^| lfh | 2 | 0.200 ± 0.000 | -0.700 | -0.600 (1 seed) |" "$dir/out5.md" || fail "retention paired over builds: $(grep '^| lfh | 2 | 0.200' "$dir/out5.md")"
echo '{"bulid": 1}' > "$sdir/lfh/seed2/build.json"
said="$("$src/launch_scripts/report_comparison.sh" "$dir/cmp" "$suite" grpo lfh 2>&1)" && fail "a broken build.json was taken"
[[ "$said" == *"$sdir/lfh/seed2/build.json: no \"build\" string in it"* ]] || fail "unclear refusal of a broken build.json: '$said'"
# The definitions say where the evaluations started: files without `states` are of the suite's
# (training) initial states; one made from held-out states among them is a mix, said.
grep -q "per task from the suite's seeded initial states, the ones runs also train from" "$dir/out.md" ||
  fail "the evaluations' states are not said: $(grep -m1 '^- Evaluation' "$dir/out.md")"
echo '{"build": "00000000000000bb"}' > "$sdir/lfh/seed2/build.json"
jq '. + {states: "held-out"}' "$sdir/grpo/seed1/eval/step_000005.json" > "$dir/x.json" && mv "$dir/x.json" "$sdir/grpo/seed1/eval/step_000005.json"
"$src/launch_scripts/report_comparison.sh" "$dir/cmp" "$suite" grpo lfh > "$dir/out6.md" 2> "$dir/err" || fail "report 6: $(cat "$dir/err")"
grep -q "per task from a mix of initial states" "$dir/out6.md" || fail "a mix of states not said: $(grep -m1 '^- Evaluation' "$dir/out6.md")"
# Why the lead fades: LfH's steps with a gradient cosine (1 − 0.2 step), the first, every fifth and
# the last; its groups kept (0.5 and 1.0); the share of relabels near the suite at step 1 (seed 1:
# all three name a suite goal or share verb and object with one; seed 2's "pick up the bowl" does
# not). GRPO has no hindsight term: no rows.
! grep -q "^Why hindsight pays" "$dir/out.md" || fail "a why table without gradient cosines"
for s in 1 2; do
  jq -c '. + {grad_cosine: (1 - 0.2 * .step)}' "$sdir/lfh/seed$s/metrics.jsonl" > "$dir/m.jsonl"
  mv "$dir/m.jsonl" "$sdir/lfh/seed$s/metrics.jsonl"
done
"$src/launch_scripts/report_comparison.sh" "$dir/cmp" "$suite" grpo lfh > "$dir/out7.md" 2> "$dir/err" || fail "report 7: $(cat "$dir/err")"
why=$(sed -n '/^| method | step | groups kept | gradient cosine | relabels near the suite |/,/^$/p' "$dir/out7.md" | grep '^| [a-z]' | grep -v '^| method ')
[ "$why" = "$(printf '| lfh | 1 | 0.75 | 0.80 | 0.50 |\n| lfh | 5 | 0.75 | 0.00 | - |\n| lfh | 10 | 0.75 | -1.00 | - |')" ] ||
  fail "the why table: $(sed -n '/^Why hindsight/,$p' "$dir/out7.md")"
echo "test_report: passed"
