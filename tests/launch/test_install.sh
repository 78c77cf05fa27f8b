#!/usr/bin/env bash
# A relocatable install: cmake --install puts the binaries, their libraries and every data file
# they read under one prefix, and a node with only that prefix runs every role. The source tree
# is hidden from the installed binaries (an empty folder mounted over it, in a mount namespace of
# their own): lfh-config checks a run config there (its suite found in the install), a
# scripted-demonstration actor rolls a group (the scene, the grammar), the relabeler evaluates a
# recording (the predicates) and the robot actor serves its page (page/). Needs root for the
# mount namespace, else skipped (77).
# Usage: test_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$(cd "$1" && pwd)" src="$(cd "$2" && pwd)"
[ "$(id -u)" = 0 ] && command -v unshare > /dev/null || { echo "test_install: needs root and unshare"; exit 77; }
dir="$(mktemp -d)"
trap '[ -n "${KEEP:-}" ] || rm -rf "$dir"' EXIT
fail() { echo "FAILED: $*" >&2; [ ! -f "$dir/log" ] || tail -n 20 "$dir/log" >&2; exit 1; }
cmake --install "$build" --prefix "$dir/prefix" > "$dir/install.log" 2>&1 || fail "cmake --install: $(tail -3 "$dir/install.log")"
for f in bin/lfh-learner bin/lfh-actor bin/lfh-robot-actor lib/liblfh_common.so share/lfh/tasks/suites/heldout_compose.yaml \
         share/lfh/tasks/predicates.yaml share/lfh/assets/tabletop.xml share/lfh/prompts/propose.txt share/lfh/page/index.html \
         share/lfh/base_policy/step_000000/meta.json; do
  [ -e "$dir/prefix/$f" ] || fail "the install has no $f"
done
readelf -d "$dir/prefix/bin/lfh-actor" | grep -q 'RUNPATH.*\$ORIGIN/../lib' || fail "the installed binaries do not find their libraries by \$ORIGIN"
cp "$src/tests/data/heldout_noisy_demos.mcap" "$dir/demos.mcap"
cat > "$dir/c.yaml" << YAML
experiment: install-$$
transport: {domain_id: 52}
actor: {suite: heldout_compose, k: 2, max_steps: 4}
robot: {backend: sim, reward: web, page_port: 0, dir: $dir/robot}
YAML
mkdir -p "$dir/empty"
# Every command below runs with the source tree replaced by an empty folder.
cat > "$dir/roles.sh" << 'SH'
set -eu
p="$1/prefix/bin"
"$p/lfh-config" --config "$1/c.yaml" check --role learner,actor,relabeler,robot
"$p/lfh-actor" --config "$1/c.yaml" --demos --k 1 --groups 1 --wait-readers 0
"$p/lfh-relabeler" --config "$1/c.yaml" evaluate --recording "$1/demos.mcap" --out "$1/evaluate.json"
"$p/lfh-robot-actor" --config "$1/c.yaml" --checkpoint "$1/prefix/share/lfh/base_policy" &
robot=$!
for _ in $(seq 1 240); do [ -s "$1/robot/page_url" ] && break; sleep 0.5; done
[ -s "$1/robot/page_url" ] || { echo "the robot actor wrote no page_url"; exit 1; }
url=$(cat "$1/robot/page_url")
"$p/lfh-vlm-stub" --help > /dev/null
kill -INT "$robot"
wait "$robot"
SH
unshare -m sh -c 'mount --bind "$1" "$2" && exec bash "$3/roles.sh" "$3"' sh "$dir/empty" "$src" "$dir" > "$dir/log" 2>&1 ||
  fail "a role failed with the source tree hidden"
grep -q "group 0 " "$dir/log" || fail "the demonstration actor rolled no group"
[ -s "$dir/evaluate.json" ] || fail "the relabeler's evaluation wrote nothing"
! grep -q "$src" "$dir/log" || fail "a process named the source tree: $(grep "$src" "$dir/log" | head -3)"
echo "test_install: passed"
