#!/usr/bin/env bash
# launch_scripts/build.sh's guard: while a launcher holds build/.in-use (shared), an up-to-date
# build passes, an out-of-date one is refused without touching a binary, LFH_BUILD_ANYWAY=1
# builds regardless, and with the lock released the build runs. A tiny ninja file stands in
# for the project's build (cmake on PATH is a shim that runs ninja).
# Usage: test_build_guard.sh SOURCE_DIR
set -euo pipefail
dir="$(mktemp -d)"
holder=""
trap '[ -z "$holder" ] || kill "$holder" 2>/dev/null; rm -rf "$dir"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }

src="$dir/src"
mkdir -p "$src/launch_scripts" "$src/build" "$dir/path"
cp "$1/launch_scripts/build.sh" "$src/launch_scripts/"
printf 'rule cp\n  command = cp $in $out\nbuild bin: cp ../in\n' > "$src/build/build.ninja"
touch "$src/build/CMakeCache.txt"
printf '#!/usr/bin/env bash\n[ "$1" = --build ] && exec ninja -C "$2"\nexit 1\n' > "$dir/path/cmake"
chmod +x "$dir/path/cmake"
export PATH="$dir/path:$PATH"
build() { (cd "$src" && launch_scripts/build.sh) 2>&1; }

echo v1 > "$src/in"
build > /dev/null || fail "first build failed"
[ "$(cat "$src/build/bin")" = v1 ] || fail "first build did not make the binary"

# A running launcher's shared lock.
( exec {fd}>>"$src/build/.in-use"; flock -s "$fd"; exec sleep 60 ) &
holder=$!
until ! flock -n -x "$src/build/.in-use" true; do sleep 0.05; done

build > /dev/null || fail "an up-to-date build was refused while in use"
sleep 1.1; echo v2 > "$src/in"        # a second later: ninja compares mtimes
said="$(build)" && fail "an out-of-date build ran while in use: $said"
[[ "$said" == *"another launcher or build is using it"*"LFH_BUILD_ANYWAY=1"* ]] || fail "unclear refusal: '$said'"
[ "$(cat "$src/build/bin")" = v1 ] || fail "the refused build replaced the binary"
said="$(cd "$src" && LFH_BUILD_ANYWAY=1 launch_scripts/build.sh 2>&1)" || fail "LFH_BUILD_ANYWAY=1 failed: $said"
[ "$(cat "$src/build/bin")" = v2 ] || fail "LFH_BUILD_ANYWAY=1 did not build"

kill "$holder"; wait "$holder" 2>/dev/null || true; holder=""
sleep 1.1; echo v3 > "$src/in"
build > /dev/null || fail "the build failed with the lock released"
[ "$(cat "$src/build/bin")" = v3 ] || fail "the build did not run with the lock released"
echo "build guard: ok"
