#!/usr/bin/env bash
# launch_scripts/lib.sh and the launchers on it: a dead process stops run_lab.sh's processes
# naming it, with nothing left following its log; method names become --set pairs through
# lfh-experiment; the launchers refuse an unreadable config and the retired LFH_* settings
# before they install or build, and a bad plan setting or config (lfh-experiment's checks)
# before a run folder exists; the soak refuses heaptrack it does not have before it starts
# anything; lfh-config check refuses a franka backend on a build without libfranka.
# Usage: test_launch_lib.sh SOURCE_DIR BIN_DIR (BIN_DIR: the built binaries)
set -euo pipefail
source "$1/launch_scripts/lib.sh"
real_bin="$(cd "$2" && pwd)"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }

# A dead process stops the others and is named with its exit code; the log follower goes too.
mkdir -p "$dir/logs"
said="$( (trap lfh_stop_all EXIT
          lfh_start actor "$dir/logs/actor.log" bash -c 'sleep 0.3; exit 3'
          # (a background job starts with SIGINT ignored; this stand-in takes it back, as the real
          # binaries do with their own handlers)
          lfh_start relabeler "$dir/logs/relabeler.log" /usr/bin/python3 -c \
            'import signal, sys, time; signal.signal(signal.SIGINT, signal.SIG_DFL); time.sleep(60)' "$dir/relabeler"
          lfh_follow "$dir/logs/learner.log" cat
          while :; do lfh_check_alive "$dir/logs"; sleep 0.1; done) 2>&1)" && fail "a dead actor went unnoticed"
[[ "$said" == *"actor exited with code 3 (see $dir/logs)"* ]] || fail "the dead actor was not named: '$said'"
! pgrep -f -- "$dir/relabeler" > /dev/null || fail "the relabeler outlived the launcher"
sleep 0.3
! pgrep -f -- "$dir/logs/learner.log" > /dev/null || fail "the log follower outlived the launcher: $(pgrep -af -- "$dir/logs/learner.log")"

# Method names become --set pairs (experiments/methods.yaml through lfh-experiment) and say
# whether the method runs a relabeler; a bad name stops the launcher with the reason.
bin="$real_bin"
lfh_method lfh-lam0.5-dual3-eta0.5
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=lfh --set relabeler.mode=lfh --set learner.hindsight_lambda=0.5 --set learner.auto_lambda=false --set learner.dual_clip=3 --set relabeler.selection=threshold --set relabeler.eta=0.5" ] &&
  [ "$RELABELER" = 1 ] || fail "lfh-lam0.5-dual3-eta0.5: ${METHOD_SETS[*]}"
lfh_method ppo-ep4-dense
[ "${METHOD_SETS[*]}" = "--set learner.algorithm=ppo --set learner.epochs=4 --set actor.reward=progress" ] && [ "$RELABELER" = 0 ] ||
  fail "ppo-ep4-dense: ${METHOD_SETS[*]}"
rc=0
said="$( (lfh_method lfh-fast) 2>&1)" || rc=$?
[ "$rc" = 2 ] && [[ "$said" == *"'fast' in method 'lfh-fast' is no option"* ]] || fail "lfh-fast: exit $rc, '$said'"

# The launchers refuse an unreadable config or a retired LFH_* setting before they install or
# build, and a bad plan setting or config before a run folder exists.
src="$dir/src"
mkdir -p "$src/launch_scripts"
cp "$1"/launch_scripts/*.sh "$src/launch_scripts/"
cp -r "$1/experiments" "$src/"
ln -s "$1/data" "$src/data"
printf '#!/usr/bin/env bash\ntouch "$(dirname "$0")/../built"\n' > "$src/launch_scripts/build.sh"
cp "$src/launch_scripts/build.sh" "$src/launch_scripts/install_deps.sh"
printf 'learner:\n  steps: 3\nactor:\n  k: 8\n' > "$src/nosuite.yaml"
printf 'learner:\n  steps: 3\nactor:\n  suite: heldout_push\n' > "$src/ok.yaml"
printf 'learner:\n  lr: 1.0e-3\nactor:\n  suite: heldout_push\n' > "$src/nosteps.yaml"
printf 'learner:\n  steps: 3\n  stepz: 4\n' > "$src/typo.yaml"
refused() {  # refused MESSAGE NOTHING_BUILT(1|0) ENV... LAUNCHER ARGS...
  local want="$1" unbuilt="$2"; shift 2
  rm -f "$src/built"
  said="$(timeout 60 env "$@" 2>&1)" && fail "accepted: $*"
  [[ "$said" == *"$want"* ]] || fail "unclear refusal of '$*': '$said'"
  [ ! -e "$src/runs" ] || fail "'$*' made runs/ before refusing"
  [ "$unbuilt" = 0 ] || [ ! -e "$src/built" ] || fail "'$*' installed or built before refusing"
}
refused "config '$src/missing.yaml' is not a readable file" 1 "$src/launch_scripts/run_local.sh" x "$src/missing.yaml"
refused "LFH_METHODS is no longer read" 1 LFH_METHODS="grpo lfh" "$src/launch_scripts/run_comparison.sh" x "$src/ok.yaml"
refused "give --set seeds=[1,2,3]" 1 LFH_SEEDS="1 2" "$src/launch_scripts/run_local.sh" x "$src/ok.yaml"
refused "give --set lanes=2" 1 LFH_PARALLEL=2 "$src/launch_scripts/pretrain.sh"
refused "'fast' in method 'lfh-fast' is no option" 0 LFH_BIN="$real_bin" \
  "$src/launch_scripts/run_comparison.sh" x "$src/ok.yaml" --set "methods=[grpo,lfh-fast]"
refused "unknown method 'trpo'" 0 LFH_BIN="$real_bin" "$src/launch_scripts/run_local.sh" x "$src/ok.yaml" --set "methods=[trpo]"
refused "'init' is '$src/nowhere': neither sft, scratch nor a checkpoint folder" 0 LFH_BIN="$real_bin" \
  "$src/launch_scripts/run_local.sh" x "$src/ok.yaml" --set "init=$src/nowhere"
refused "lanes" 0 LFH_BIN="$real_bin" "$src/launch_scripts/run_comparison.sh" x "$src/ok.yaml" --set lanes=two
refused "suite 'train' is the demonstrations' (demos.suite) of the sft init" 0 LFH_BIN="$real_bin" \
  "$src/launch_scripts/run_local.sh" x "$src/nosuite.yaml" --set init=sft --set "suites=[train]"
refused "learner.steps is 0" 0 LFH_BIN="$real_bin" "$src/launch_scripts/run_comparison.sh" x "$src/nosteps.yaml"
refused "unknown key 'learner.stepz'" 0 LFH_BIN="$real_bin" "$src/launch_scripts/run_local.sh" x "$src/typo.yaml"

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
