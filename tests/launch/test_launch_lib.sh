#!/usr/bin/env bash
# launch_scripts/lib.sh: two launchers on one experiment folder take turns, an evaluation
# another launcher finished while this one waited is not made twice, a dead process stops the
# run, method names become --set pairs, bad methods and configs are refused early, and the soak
# refuses heaptrack it does not have before it starts anything.
# Usage: test_launch_lib.sh SOURCE_DIR BIN_DIR (BIN_DIR: the built binaries, for lfh-config)
set -euo pipefail
source "$1/launch_scripts/lib.sh"
real_bin="$(cd "$2" && pwd)"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }

# A second holder waits for the first and says so.
( lfh_lock "$dir/.lock" fd; echo first >> "$dir/order"; sleep 1; echo first-done >> "$dir/order" ) &
until [ -s "$dir/order" ]; do sleep 0.05; done  # the first holds the lock
said="$(lfh_lock "$dir/.lock" fd; echo second >> "$dir/order")"
wait
[ "$(tr '\n' ' ' < "$dir/order")" = "first first-done second " ] || fail "order: $(cat "$dir/order")"
[[ "$said" == *"waiting for another launcher working on $dir"* ]] || fail "no waiting message: '$said'"

# Two concurrent evaluations of one checkpoint into one file: lfh-eval runs once.
bin="$dir/bin"
mkdir -p "$bin"
cat > "$bin/lfh-eval" <<'FAKE'
#!/usr/bin/env bash
while [ $# -gt 0 ]; do [ "$1" = --out ] && out="$2"; shift; done
echo run >> "$(dirname "$0")/calls"
echo "[eval:0] task_a: 1/1 (100 %)" >&2
sleep 1
echo "success 0.500 (1/2) on suite"
echo '{"suite": "suite", "result": {"success_rate": 0.5}}' > "$out"
FAKE
chmod +x "$bin/lfh-eval"
lfh_eval ck suite 1 "$dir/eval/a.json" "$dir/eval.log" > /dev/null &
until [ -s "$bin/calls" ]; do sleep 0.05; done  # the first is evaluating, under the lock
lfh_eval ck suite 1 "$dir/eval/a.json" "$dir/eval.log" > /dev/null
wait
[ "$(wc -l < "$bin/calls")" -eq 1 ] || fail "lfh-eval ran $(wc -l < "$bin/calls") times"
[ -s "$dir/eval/a.json" ] && [ ! -e "$dir/eval/a.json.part" ] || fail "result not moved into place"
# An evaluation of another suite where this one's would go is refused, naming both.
said="$( (lfh_eval ck other_suite 1 "$dir/eval/a.json" "$dir/eval.log") 2>&1)" && fail "another suite's result was reused"
[[ "$said" == *"is an evaluation on 'suite', not on 'other_suite'"* ]] || fail "unclear refusal: '$said'"
[ "$(wc -l < "$bin/calls")" -eq 1 ] || fail "lfh-eval ran for the refused evaluation"
# The terminal gets the result, the log the per-task progress; a failing lfh-eval stops the
# launcher with the log's end and leaves no result.
said="$(lfh_eval ck suite 1 "$dir/eval/b.json" "$dir/evalb.log" 2>&1)"
[[ "$said" == *"success 0.500 (1/2) on suite"* ]] || fail "no result line: '$said'"
[[ "$said" != *"task_a"* ]] && grep -q "task_a: 1/1" "$dir/evalb.log" || fail "progress not in the log only: '$said'"
mkdir -p "$dir/bad"
printf '#!/usr/bin/env bash\necho "[eval:0] no checkpoint at ck" >&2\nexit 5\n' > "$dir/bad/lfh-eval"
chmod +x "$dir/bad/lfh-eval"
said="$(bash -euo pipefail -c 'source "$1/launch_scripts/lib.sh"; bin="$2/bad"
  lfh_eval ck suite 1 "$2/eval/c.json" "$2/evalc.log"; echo went-on' _ "$1" "$dir" 2>&1)" &&
  fail "a failed evaluation returned success: '$said'"
[[ "$said" == *"exited with code 5"*"no checkpoint at ck"* && "$said" != *went-on* ]] ||
  fail "unclear failed evaluation: '$said'"
[ ! -e "$dir/eval/c.json" ] || fail "a failed evaluation left a result"

# SFT: made once, skipped when its checkpoint exists, and a failing lfh-learner stops the launcher.
run_dir="$dir"; common=(--config c.yaml --domain 0); experiment=x
printf '#!/usr/bin/env bash\nwhile [ $# -gt 0 ]; do [ "$1" = --out ] && out="$2"; shift; done\necho sft >> "$(dirname "$0")/sft_calls"\nmkdir -p "$out/step_000000"; echo {} > "$out/step_000000/meta.json"\n' > "$bin/lfh-learner"
chmod +x "$bin/lfh-learner"
lfh_sft demos "$dir/sft" > /dev/null
lfh_sft demos "$dir/sft" > /dev/null
[ "$(wc -l < "$bin/sft_calls")" -eq 1 ] || fail "SFT ran $(wc -l < "$bin/sft_calls") times"
printf '#!/usr/bin/env bash\nexit 4\n' > "$bin/lfh-learner"
# (A process of its own: errexit is off inside anything whose status this script tests.)
bash -euo pipefail -c 'source "$1/launch_scripts/lib.sh"; bin="$2/bin" run_dir="$2" common=() experiment=x
  lfh_sft demos "$2/sft2" > /dev/null; echo went-on > "$2/went_on"' _ "$1" "$dir" 2>/dev/null &&
  fail "a failed SFT returned success"
[ ! -e "$dir/went_on" ] || fail "the launcher went on after a failed SFT"

# Demonstrations: the terminal gets a count per hundred groups, the log every group line.
printf '#!/usr/bin/env bash\nwhile [ $# -gt 0 ]; do [ "$1" = -o ] && out="$2"; shift; done\nsleep 0.3; echo mcap > "$out"\n' > "$bin/lfh-record"
printf '#!/usr/bin/env bash\nfor i in $(seq 0 249); do echo "[actor:0] group $i train/x (policy v0): 1/1 succeeded" >&2; done\n' > "$bin/lfh-actor"
chmod +x "$bin/lfh-record" "$bin/lfh-actor"
mkdir -p "$dir/logs"
said="$(lfh_record_demos "$dir/demos.mcap" train 250)"
[ -s "$dir/demos.mcap" ] && [ ! -e "$dir/demos.mcap.part" ] || fail "demonstrations not moved into place"
[ "$(grep -c '] group ' "$dir/logs/demos-actor.log")" -eq 250 ] || fail "the demos log lacks group lines"
[[ "$said" != *"] group "* ]] || fail "group lines reached the terminal: '$said'"
[ "$(grep -o 'demonstrations [0-9]*/250' <<< "$said" | tr '\n' ' ')" = "demonstrations 100/250 demonstrations 200/250 demonstrations 250/250 " ] ||
  fail "demonstration counts: '$said'"
[ -z "$progress_pid" ] || fail "the count's filter was left running"

# A run whose actor dies: the launcher stops, and leaves nothing behind that holds the run's lock.
printf '#!/usr/bin/env bash\nexit 3\n' > "$bin/lfh-actor"
# (A background job of a script starts with SIGINT ignored and a bash script cannot trap it, so
# this learner ends by itself; the real binaries install their own handlers.)
printf '#!/usr/bin/env bash\nfor i in $(seq 25); do echo "[learner:0] step 1/9" >&2; sleep 0.2; done\n' > "$bin/lfh-learner"
chmod +x "$bin/lfh-actor" "$bin/lfh-learner"
cat > "$bin/lfh-config" <<'FAKE'
#!/usr/bin/env bash
echo "config $*" > "$(dirname "$0")/config_call"; echo "experiment: x"
FAKE
chmod +x "$bin/lfh-config"
said="$( (common=(--config c.yaml --domain 0); METHOD_SETS=(--set learner.algorithm=grpo); RELABELER=0
          RUN_SETS=(--set actor.seed=4)
          trap lfh_stop_all EXIT
          lfh_train_run crash "$dir/run" part init 9 "$dir/run/logs") 2>&1)" && fail "a dead actor went unnoticed"
[[ "$said" == *"actor exited with code 3"* ]] || fail "the dead actor was not named: '$said'"
flock -n "$dir/run/.lock" true || fail "the run's lock is still held after the launcher stopped"
# Nothing the launcher started follows the learner's log any more (its progress filter's tail
# has the log's path on its command line).
sleep 0.3
! pgrep -f -- "$dir/run/logs/learner.log" > /dev/null || fail "the progress filter outlived the launcher: $(pgrep -af -- "$dir/run/logs/learner.log")"
# The run's config.yaml is what its processes read: the common config, the method's and the
# run's --set pairs and the step budget.
[ "$(cat "$bin/config_call")" = "config --config c.yaml --domain 0 --experiment part --set learner.algorithm=grpo --set actor.seed=4 --set learner.steps=9 dump" ] ||
  fail "config dump call: $(cat "$bin/config_call")"
grep -q "experiment: x" "$dir/run/config.yaml" || fail "no config.yaml in the run folder"

# Method names become --set pairs for every process; options chain; a bad name, a bad option
# or an option without its number is refused with the reason.
lfh_method lfh-lam0.5-dual3-eta0.5
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=lfh --set relabeler.mode=lfh --set learner.hindsight_lambda=0.5 --set learner.auto_lambda=false --set learner.dual_clip=3 --set relabeler.selection=threshold --set relabeler.eta=0.5" ] &&
  [ "$RELABELER" = 1 ] || fail "lfh-lam0.5-dual3-eta0.5: ${METHOD_SETS[*]}"
lfh_method reward-only
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=lfh --set relabeler.mode=reward-only" ] && [ "$RELABELER" = 1 ] ||
  fail "reward-only: ${METHOD_SETS[*]}"
lfh_method grpo
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=grpo" ] && [ "$RELABELER" = 0 ] || fail "grpo: ${METHOD_SETS[*]}"
lfh_method grpo-std0.5-dual3
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=grpo --set learner.exploration_std=0.5 --set learner.dual_clip=3" ] &&
  [ "$RELABELER" = 0 ] || fail "grpo-std0.5-dual3: ${METHOD_SETS[*]}"
lfh_method lfh-std0.5-all-autocap
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=lfh --set relabeler.mode=lfh --set learner.exploration_std=0.5 --set relabeler.selection=all --set learner.auto_cap=true" ] ||
  fail "lfh-std0.5-all-autocap: ${METHOD_SETS[*]}"
lfh_method grpo-dense
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=grpo --set actor.reward=progress" ] && [ "$RELABELER" = 0 ] ||
  fail "grpo-dense: ${METHOD_SETS[*]}"
lfh_method lfh-random0.7-dec-wcap2-kl0.001-nounsure
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=lfh --set relabeler.mode=lfh --set relabeler.selection=random --set relabeler.fraction=0.7 --set learner.hindsight_ratio=decoupled --set learner.hindsight_weight_cap=2 --set learner.kl_beta=0.001 --set learner.kl_hindsight=true --set relabeler.prompt.unsure=false" ] ||
  fail "lfh-random0.7-dec-wcap2-kl0.001-nounsure: ${METHOD_SETS[*]}"
lfh_method lfh-dec-fade
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=lfh --set relabeler.mode=lfh --set learner.hindsight_ratio=decoupled --set learner.hindsight_fade=true" ] ||
  fail "lfh-dec-fade: ${METHOD_SETS[*]}"
lfh_method ppo-ep4-dense
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=ppo --set learner.epochs=4 --set actor.reward=progress" ] && [ "$RELABELER" = 0 ] ||
  fail "ppo-ep4-dense: ${METHOD_SETS[*]}"
lfh_method lfh-ppo-dec-fade
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=lfh-ppo --set relabeler.mode=lfh --set learner.hindsight_ratio=decoupled --set learner.hindsight_fade=true" ] && [ "$RELABELER" = 1 ] ||
  fail "lfh-ppo-dec-fade: ${METHOD_SETS[*]}"
lfh_method lfh-ppo-dec-fade-pull0.25
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=lfh-ppo --set relabeler.mode=lfh --set learner.hindsight_ratio=decoupled --set learner.hindsight_fade=true --set learner.auto_lambda=true --set learner.hindsight_pull=0.25" ] ||
  fail "lfh-ppo-dec-fade-pull0.25: ${METHOD_SETS[*]}"
lfh_method rephrase-only-dec-fade
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=lfh --set relabeler.mode=rephrase-only --set learner.hindsight_ratio=decoupled --set learner.hindsight_fade=true" ] && [ "$RELABELER" = 1 ] ||
  fail "rephrase-only-dec-fade: ${METHOD_SETS[*]}"
lfh_method reward-only
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=lfh --set relabeler.mode=reward-only" ] || fail "reward-only: ${METHOD_SETS[*]}"
lfh_method grpo-lr0.0001
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=grpo --set learner.lr=0.0001" ] || fail "grpo-lr0.0001: ${METHOD_SETS[*]}"
lfh_method lfh-dec-fade-err0.005-nounsure
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=lfh --set relabeler.mode=lfh --set learner.hindsight_ratio=decoupled --set learner.hindsight_fade=true --set relabeler.oracle.error_scale=0.005 --set relabeler.prompt.unsure=false" ] ||
  fail "lfh-dec-fade-err0.005-nounsure: ${METHOD_SETS[*]}"
lfh_method grpo-ep8
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=grpo --set learner.epochs=8" ] || fail "grpo-ep8: ${METHOD_SETS[*]}"
# Every method's pairs are settings the config code accepts (the real lfh-config).
for m in grpo grpo-std0.5-dual3 grpo-dense lfh lfh-lam0.5-dual3-eta0.5 lfh-std0.5-all-autocap lfh-random lfh-random0.7 \
         lfh-dec-wcap2 lfh-dec-fade lfh-ppo-dec-fade lfh-ppo-dec-fade-pull0.25 lfh-dec-fade-lr0.001 ppo ppo-ep8 grpo-ep1 lfh-ep4 lfh-kl0.001 lfh-nonothing lfh-nounsure lfh-dec-fade-err0.005 rephrase-only reward-only random-reward reward-only-dec-fade random-reward-all; do
  lfh_method "$m"
  "$real_bin/lfh-config" "${METHOD_SETS[@]}" check || fail "method $m: its --set pairs are refused"
done
lfh_method lfh-lam0.5-dual3
[ "$("$real_bin/lfh-config" "${METHOD_SETS[@]}" get learner.dual_clip)" = 3 ] || fail "dual clip not applied"
# lamX fixes lambda even where the config turns the auto lambda on (it would replace X otherwise).
printf 'learner:\n  auto_lambda: true\n' > "$dir/auto.yaml"
[ "$("$real_bin/lfh-config" --config "$dir/auto.yaml" "${METHOD_SETS[@]}" get learner.auto_lambda)" = false ] ||
  fail "lfh-lam0.5 left the config's auto lambda on"
# The object-list ablation is one of the VLM's prompt: with the oracle it would be plain LfH, so refused.
lfh_method lfh-noobjects
"$real_bin/lfh-config" "${METHOD_SETS[@]}" --set relabeler.backend=openai check || fail "lfh-noobjects refused with the VLM backend"
said="$("$real_bin/lfh-config" "${METHOD_SETS[@]}" check 2>&1)" && fail "lfh-noobjects accepted with the oracle"
[[ "$said" == *"no meaning for the oracle backend"* ]] || fail "unclear refusal of lfh-noobjects with the oracle: '$said'"
for bad in "ppox:unknown method 'ppox'" "ppo-fade:'fade' in method 'ppo-fade' is an LfH option" \
           "grpo-ppo:'ppo' in method 'grpo-ppo' is an LfH option" \
           "grpo-ep0:'ep0' in method 'grpo-ep0' needs a whole number of epochs" "lfh-ep2.5:'ep2.5' in method 'lfh-ep2.5' needs a whole number" \
           "lfh-lamx:'lamx' in method 'lfh-lamx' needs a number" "grpo-lr1e:'lr1e' in method 'grpo-lr1e' needs a number" \
           "lfh-eta:'eta' in method 'lfh-eta' needs a number" "lfh-fast:unknown option 'fast' in method 'lfh-fast'" \
           "grpo-lam0.5:'lam0.5' in method 'grpo-lam0.5' is an LfH option" "grpo-std:'std' in method 'grpo-std' needs a number" \
           "grpo-autocap:'autocap' in method 'grpo-autocap' is an LfH option" \
           "grpox:unknown method 'grpox'" "lfh-random2:the random fraction is a number in [0, 1]" \
           "grpo-dec:'dec' in method 'grpo-dec' is an LfH option" "lfh-wcap:'wcap' in method 'lfh-wcap' needs a number" \
           "lfh-pull:'pull' in method 'lfh-pull' needs a number" "rephrase-onlyx:unknown method 'rephrase-onlyx'" \
           "reward-only-fast:unknown option 'fast' in method 'reward-only-fast'" "ppo-pull0.5:'pull0.5' in method 'ppo-pull0.5' is an LfH option" \
           "lfh-err:'err' in method 'lfh-err' needs a number" \
           "lfh-lam0.5-pull0.25:has both lamX (a fixed lambda) and pullX" "grpo-err0.005:'err0.005' in method 'grpo-err0.005' is an LfH option"; do
  said="$( (lfh_method "${bad%%:*}") 2>&1)" && fail "method ${bad%%:*} accepted"
  [[ "$said" == *"${bad#*:}"* ]] || fail "unclear refusal of ${bad%%:*}: '$said'"
done

# The launchers refuse a bad method name or an unreadable config before they install or build,
# and a config with bad contents (checked by lfh-config, once built) before a run folder exists.
src="$dir/src"
mkdir -p "$src/launch_scripts/configs"
cp "$1"/launch_scripts/*.sh "$src/launch_scripts/"
printf '#!/usr/bin/env bash\ntouch "$(dirname "$0")/../built"\n' > "$src/launch_scripts/build.sh"
cp "$src/launch_scripts/build.sh" "$src/launch_scripts/install_deps.sh"
printf 'learner:\n  steps: 3\nactor:\n  k: 8\n' > "$src/nosuite.yaml"
printf 'learner:\n  steps: 3\nactor:\n  suite: heldout_push\n' > "$src/ok.yaml"
printf 'learner:\n  lr: 1.0e-3\nactor:\n  suite: heldout_push\n' > "$src/nosteps.yaml"
printf 'learner:\n  steps: 3\n  stepz: 4\n' > "$src/typo.yaml"
refused() {  # refused MESSAGE NOTHING_BUILT(1|0) ENV... LAUNCHER ARGS...
  local want="$1" unbuilt="$2"; shift 2
  rm -f "$src/built"
  said="$(env "$@" 2>&1)" && fail "accepted: $*"
  [[ "$said" == *"$want"* ]] || fail "unclear refusal of '$*': '$said'"
  [ ! -e "$src/runs" ] || fail "'$*' made runs/ before refusing"
  [ "$unbuilt" = 0 ] || [ ! -e "$src/built" ] || fail "'$*' installed or built before refusing"
}
refused "unknown option 'fast' in method 'lfh-fast'" 1 LFH_METHODS="grpo lfh-fast" \
  "$src/launch_scripts/run_comparison.sh" x "$src/ok.yaml"
refused "unknown method 'trpo'" 1 LFH_METHODS="trpo" "$src/launch_scripts/run_local.sh" x "$src/ok.yaml"
refused "config '$src/missing.yaml' is not a readable file" 1 "$src/launch_scripts/run_local.sh" x "$src/missing.yaml"
refused "LFH_INIT='$src/nowhere' is neither 'sft' nor a checkpoint directory" 1 LFH_INIT="$src/nowhere" \
  "$src/launch_scripts/run_local.sh" x "$src/ok.yaml"
refused "LFH_PARALLEL='two' is not a whole number" 1 LFH_PARALLEL=two "$src/launch_scripts/run_comparison.sh" x "$src/ok.yaml"
refused "actor.suite is 'train'" 0 LFH_BIN="$real_bin" LFH_INIT=sft "$src/launch_scripts/run_local.sh" x "$src/nosuite.yaml"
refused "learner.steps is 0" 0 LFH_BIN="$real_bin" "$src/launch_scripts/run_comparison.sh" x "$src/nosteps.yaml"
refused "unknown key 'learner.stepz'" 0 LFH_BIN="$real_bin" LFH_INIT=sft "$src/launch_scripts/run_local.sh" x "$src/typo.yaml"

# The soak under heaptrack on a machine without heaptrack: exit 2, says what to install, and has
# started no process (the check comes before the learner, relabeler and actor are launched).
mkdir -p "$dir/soakbin" "$dir/nopath"
for b in lfh-learner lfh-relabeler lfh-actor; do  # stand-ins that leave a mark; touch by path (PATH is bare)
  printf '#!/bin/sh\n%s "%s/soak-started"\n' "$(command -v touch)" "$dir" > "$dir/soakbin/$b"
  chmod +x "$dir/soakbin/$b"
done
# What the soak runs before its launches, so that a check moved after them reaches the stand-ins.
for t in mkdir mktemp cat; do ln -s "$(command -v $t)" "$dir/nopath/$t"; done
rc=0
said="$(LFH_SOAK_HEAPTRACK=1 PATH="$dir/nopath" "$BASH" "$1/bench/soak.sh" "$dir/soakbin" "$1" "$dir/soak" 2>&1)" || rc=$?
[ "$rc" = 2 ] || fail "soak without heaptrack exited $rc, not 2: '$said'"
[[ "$said" == *"LFH_SOAK_HEAPTRACK=1 needs heaptrack (apt-get install heaptrack)"* ]] || fail "unclear soak refusal: '$said'"
[ ! -e "$dir/soak-started" ] || fail "soak started a process before refusing"
[ ! -e "$dir/soak/soak.tsv" ] || fail "soak wrote soak.tsv before refusing"

# lfh-config check refuses a franka robot backend on a build without libfranka (lfh-robot-actor
# would), names the way out for a host without a robot actor, and takes the config there.
if "$real_bin/lfh-config" --config "$1/launch_scripts/configs/lab_fr3.yaml" check --role robot 2> "$dir/franka.err"; then
  grep -q "no libfranka" "$dir/franka.err" && fail "check passed yet said no libfranka"
  echo "test_launch_lib: this build has libfranka; the refusal is not tested"
else
  grep -q "this build of lfh has no libfranka" "$dir/franka.err" || fail "unclear franka refusal: $(cat "$dir/franka.err")"
  grep -q "check --role learner,relabeler" "$dir/franka.err" || fail "the refusal names no way out: $(cat "$dir/franka.err")"
  "$real_bin/lfh-config" --config "$1/launch_scripts/configs/lab_fr3.yaml" check --role learner,relabeler ||
    fail "a learner host's check refuses the lab config"
fi
"$real_bin/lfh-config" --config "$1/launch_scripts/configs/lab_sim.yaml" check || fail "lab_sim.yaml does not check"

echo "test_launch_lib: passed"
