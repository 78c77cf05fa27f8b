#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs every test through ctest.
# Extra arguments go to ctest (e.g. -L quick).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
launch_scripts/install_deps.sh
launch_scripts/build.sh
exec {in_use}>>build/.in-use   # the tests run build/bin: build.sh refuses to relink under them
flock -s "$in_use"
cd build
ctest --output-on-failure -j "${LFH_TEST_JOBS:-2}" "$@"
