# Sourced by the multi-process shell tests (tests/tools/test_*.sh BIN_DIR SOURCE_DIR): `bin` and
# `src` from the arguments, a fresh folder `dir` (kept with KEEP=1, for a look after a failure),
# `pids` (every process a test starts; on exit each gets SIGINT, then SIGKILL a second later),
# `fail MESSAGE` (exit 1; a test may define `on_fail` to print its logs first); a test may
# define `on_exit` for what else it must undo (network namespaces), run after the processes stop.
set -euo pipefail
bin="$(cd "$1" && pwd)" src="$(cd "$2" && pwd)"
dir="$(mktemp -d)"
pids=()
test_cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2> /dev/null || true; done
  sleep 1
  for p in "${pids[@]}"; do kill -KILL "$p" 2> /dev/null || true; done
  if declare -F on_exit > /dev/null; then on_exit || true; fi
  [ -n "${KEEP:-}" ] || rm -rf "$dir"
}
trap test_cleanup EXIT
fail() {
  echo "FAILED: $*" >&2
  if declare -F on_fail > /dev/null; then on_fail >&2 || true; fi
  exit 1
}
