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
sleep 0.3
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
echo '{"success": 0.5}' > "$out"
FAKE
chmod +x "$bin/lfh-eval"
lfh_eval ck suite 1 "$dir/eval/a.json" "$dir/eval.log" > /dev/null &
sleep 0.3
lfh_eval ck suite 1 "$dir/eval/a.json" "$dir/eval.log" > /dev/null
wait
[ "$(wc -l < "$bin/calls")" -eq 1 ] || fail "lfh-eval ran $(wc -l < "$bin/calls") times"
[ -s "$dir/eval/a.json" ] && [ ! -e "$dir/eval/a.json.part" ] || fail "result not moved into place"
# A method's learner settings: an existing key replaced, a missing one added to learner:.
printf 'experiment: x\nlearner:\n  lr: 3.0e-4\n  hindsight_lambda: 1.0\nactor:\n  k: 8\n' > "$dir/base.yaml"
lfh_config_with "$dir/base.yaml" "$dir/variant.yaml" hindsight_lambda=0.5 dual_clip=3
expected=$'experiment: x\nlearner:\n  dual_clip: 3\n  lr: 3.0e-4\n  hindsight_lambda: 0.5\nactor:\n  k: 8'
[ "$(cat "$dir/variant.yaml")" = "$expected" ] || fail "variant config: $(cat "$dir/variant.yaml")"
grep -q "hindsight_lambda: 1.0" "$dir/base.yaml" || fail "the base config was changed"

echo "test_launch_lib: passed"
