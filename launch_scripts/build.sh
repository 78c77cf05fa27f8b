#!/usr/bin/env bash
# Configures and builds lfh into build/ (binaries in build/bin). Two jobs: this machine class
# has two cores, and libtorch translation units need ~1 GiB each.
#
# A launcher holds a shared lock on build/.in-use while its processes run from build/bin; a
# relink under it has broken a run (a process started from a half-written binary), so a build
# that has work to do needs the lock alone and otherwise refuses. LFH_BUILD_ANYWAY=1 builds
# regardless (the running processes keep their loaded binaries; only new starts are at risk).
#
# launch_scripts/build.sh [--prefix P]: with --prefix, then installs into P (P/bin, P/lib,
# P/share/lfh: every data file the binaries read), for nodes that have the install and not the
# source tree (common/data_files.hpp).
set -euo pipefail
prefix=""
case "${1:-}" in
  "") ;;
  --prefix) [ -n "${2:-}" ] || { echo "build.sh: --prefix needs a folder" >&2; exit 2; }; prefix="$(realpath -m "$2")" ;;
  *) echo "build.sh: unknown option '$1' (--prefix P)" >&2; exit 2 ;;
esac
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
mkdir -p build
exec {in_use}>>build/.in-use
if ! flock -n -x "$in_use"; then
  if [ -f build/build.ninja ] && ninja -C build -n 2>/dev/null | grep -q "no work to do"; then
    exit 0
  fi
  if [ "${LFH_BUILD_ANYWAY:-0}" != 1 ]; then
    echo "build.sh: build/ is out of date, but another launcher or build is using it (a lock on" \
         "build/.in-use); building now would replace binaries under a running job. Wait for it," \
         "or set LFH_BUILD_ANYWAY=1." >&2
    exit 2
  fi
  echo "build.sh: LFH_BUILD_ANYWAY=1: building while build/ is in use" >&2
fi
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE="${LFH_BUILD_TYPE:-RelWithDebInfo}"
fi
cmake --build build -j "${LFH_JOBS:-2}"
if [ -n "$prefix" ]; then
  cmake --install build --prefix "$prefix" > /dev/null
  echo "build.sh: installed into $prefix (bin/, lib/, share/lfh/)"
fi
