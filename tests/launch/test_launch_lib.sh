#!/usr/bin/env bash
# launch_scripts/lib.sh's locking: two launchers on one experiment folder take turns, and an
# evaluation another launcher finished while this one waited is not made twice.
# Usage: test_launch_lib.sh SOURCE_DIR
set -euo pipefail
source "$1/launch_scripts/lib.sh"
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
said="$( (common=(--config c.yaml --domain 0); LEARNER_ARGS=(); RELABELER_ARGS=(); ACTOR_ARGS=()
          trap lfh_stop_all EXIT
          lfh_train_run crash "$dir/run" part init 9 "$dir/run/logs") 2>&1)" && fail "a dead actor went unnoticed"
[[ "$said" == *"actor exited with code 3"* ]] || fail "the dead actor was not named: '$said'"
flock -n "$dir/run/.lock" true || fail "the run's lock is still held after the launcher stopped"
! pgrep -f "tail -n 0 -F $dir/run/logs/learner.log" > /dev/null || fail "the progress filter outlived the launcher"

# A method's learner settings: an existing key replaced, a missing one added to learner:.
printf 'experiment: x\nlearner:\n  lr: 3.0e-4\n  hindsight_lambda: 1.0\n  seed: 1\nactor:\n  k: 8\n  seed: 1\n' > "$dir/base.yaml"
lfh_config_with "$dir/base.yaml" "$dir/variant.yaml" hindsight_lambda=0.5 dual_clip=3 seed=5
expected=$'experiment: x\nlearner:\n  dual_clip: 3\n  lr: 3.0e-4\n  hindsight_lambda: 0.5\n  seed: 5\nactor:\n  k: 8\n  seed: 1'
[ "$(cat "$dir/variant.yaml")" = "$expected" ] || fail "variant config: $(cat "$dir/variant.yaml")"
grep -q "hindsight_lambda: 1.0" "$dir/base.yaml" || fail "the base config was changed"

# Method names: options chain; a bad name, a bad option or an option without its number is
# refused with the reason.
lfh_method lfh-lam0.5-dual3-eta0.5
[ "${LEARNER_ARGS[*]}" = "--algorithm lfh" ] || fail "learner args: ${LEARNER_ARGS[*]}"
[ "${RELABELER_ARGS[*]}" = "--mode lfh --selection threshold --eta 0.5" ] || fail "relabeler args: ${RELABELER_ARGS[*]}"
[ "${METHOD_SETTINGS[*]}" = "hindsight_lambda=0.5 dual_clip=3" ] || fail "settings: ${METHOD_SETTINGS[*]}"
lfh_method reward-only
[ "${LEARNER_ARGS[*]}" = "--algorithm lfh --relabel-mode reward-only" ] && [ "${RELABELER_ARGS[*]}" = "--mode reward-only" ] &&
  [ "${#METHOD_SETTINGS[@]}" -eq 0 ] || fail "reward-only: ${LEARNER_ARGS[*]} / ${RELABELER_ARGS[*]}"
lfh_method grpo
[ "${LEARNER_ARGS[*]}" = "--algorithm grpo" ] && [ "${#RELABELER_ARGS[@]}" -eq 0 ] || fail "grpo: ${RELABELER_ARGS[*]}"
lfh_method grpo-std0.5
[ "${LEARNER_ARGS[*]}" = "--algorithm grpo --exploration-std 0.5" ] && [ "${#RELABELER_ARGS[@]}" -eq 0 ] ||
  fail "grpo-std0.5: ${LEARNER_ARGS[*]} / ${RELABELER_ARGS[*]}"
lfh_method grpo-dual3
[ "${LEARNER_ARGS[*]}" = "--algorithm grpo" ] && [ "${METHOD_SETTINGS[*]}" = "dual_clip=3" ] &&
  [ "${#RELABELER_ARGS[@]}" -eq 0 ] || fail "grpo-dual3: ${LEARNER_ARGS[*]} / ${METHOD_SETTINGS[*]}"
lfh_method lfh-std0.5-all
[ "${LEARNER_ARGS[*]}" = "--algorithm lfh --exploration-std 0.5" ] && [ "${RELABELER_ARGS[*]}" = "--mode lfh --selection all" ] ||
  fail "lfh-std0.5-all: ${LEARNER_ARGS[*]} / ${RELABELER_ARGS[*]}"
for bad in "ppo:unknown method 'ppo'" "lfh-lamx:'lamx' in method 'lfh-lamx' needs a number" \
           "lfh-eta:'eta' in method 'lfh-eta' needs a number" "lfh-fast:unknown option 'fast' in method 'lfh-fast'" \
           "grpo-lam0.5:'lam0.5' in method 'grpo-lam0.5' is an LfH option" "grpo-std:'std' in method 'grpo-std' needs a number" \
           "grpo-autocap:'autocap' in method 'grpo-autocap' is an LfH option" \
           "grpox:unknown method 'grpox'"; do
  said="$( (lfh_method "${bad%%:*}") 2>&1)" && fail "method ${bad%%:*} accepted"
  [[ "$said" == *"${bad#*:}"* ]] || fail "unclear refusal of ${bad%%:*}: '$said'"
done

# The launchers refuse a bad method or config before they install, build or make a run folder.
src="$dir/src"
mkdir -p "$src/launch_scripts/configs"
cp "$1"/launch_scripts/*.sh "$src/launch_scripts/"
printf '#!/usr/bin/env bash\ntouch "$(dirname "$0")/../built"\n' > "$src/launch_scripts/build.sh"
cp "$src/launch_scripts/build.sh" "$src/launch_scripts/install_deps.sh"
printf 'learner:\n  steps: 3\nactor:\n  k: 8\n' > "$src/nosuite.yaml"
printf 'learner:\n  steps: 3\nactor:\n  suite: heldout_push\n' > "$src/ok.yaml"
printf 'learner:\n  lr: 1.0e-3\nactor:\n  suite: heldout_push\n' > "$src/nosteps.yaml"
refused() {  # refused MESSAGE ENV... -- LAUNCHER ARGS...
  local want="$1"; shift
  said="$(env "$@" 2>&1)" && fail "accepted: $*"
  [[ "$said" == *"$want"* ]] || fail "unclear refusal of '$*': '$said'"
  [ ! -e "$src/built" ] && [ ! -e "$src/runs" ] || fail "'$*' built or made runs/ before refusing"
}
refused "unknown option 'fast' in method 'lfh-fast'" LFH_METHODS="grpo lfh-fast" \
  "$src/launch_scripts/run_comparison.sh" x "$src/ok.yaml"
refused "unknown method 'ppo'" LFH_METHODS="ppo" "$src/launch_scripts/run_local.sh" x "$src/ok.yaml"
refused "has no actor.suite" "$src/launch_scripts/run_local.sh" x "$src/nosuite.yaml"
refused "config '$src/missing.yaml' is not a readable file" "$src/launch_scripts/run_local.sh" x "$src/missing.yaml"
refused "has no learner.steps" "$src/launch_scripts/run_comparison.sh" x "$src/nosteps.yaml"

echo "test_launch_lib: passed"
