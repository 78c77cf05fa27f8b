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
sleep 1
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

echo "test_launch_lib: passed"
