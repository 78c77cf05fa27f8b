#!/usr/bin/env bash
# Configures and builds lfh into build/ (binaries in build/bin). Two jobs: this machine class
# has two cores, and libtorch translation units need ~1 GiB each.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE="${LFH_BUILD_TYPE:-RelWithDebInfo}"
fi
cmake --build build -j "${LFH_JOBS:-2}"
