#!/usr/bin/env bash
# Every tracked C++ file is as clang-format (.clang-format at the top) leaves it. Skipped, saying
# why, where clang-format is missing or of another major version than the one the tree was
# formatted with (14, Debian bookworm's: others break lines differently).
# Usage: test_format.sh SOURCE_DIR
set -euo pipefail
src="$1"
if ! command -v clang-format > /dev/null; then echo "SKIPPED: clang-format is not installed"; exit 77; fi
major=$(clang-format --version | sed -n 's/.*version \([0-9]*\).*/\1/p')
if [ "$major" != 14 ]; then echo "SKIPPED: clang-format $major, the tree is formatted with 14"; exit 77; fi
cd "$src"
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
[ "${#files[@]}" -gt 50 ] || { echo "FAILED: only ${#files[@]} C++ files found in $src"; exit 1; }
bad=()
for f in "${files[@]}"; do clang-format --dry-run -Werror "$f" > /dev/null 2>&1 || bad+=("$f"); done
if [ "${#bad[@]}" -gt 0 ]; then
  echo "FAILED: not formatted (clang-format -i FILE): ${bad[*]}"
  exit 1
fi
echo "test_format: passed (${#files[@]} files)"
