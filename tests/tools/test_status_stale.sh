#!/usr/bin/env bash
# lfh-status --fail-stale, the launchers' supervisor: a healthy process is left alone; one that
# stops sending heartbeats (SIGSTOP: hung) or dies without a word (SIGKILL) is named and the
# supervisor exits 3 within the limit.
# Usage: test_status_stale.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
common=(--domain 49 --experiment "stale-$$")

# supervised SIGNAL: a recorder (it heartbeats and records nothing here) under a supervisor with
# a 3 s limit; after 5 healthy seconds the recorder gets SIGNAL; the supervisor must name it.
supervised() {
  "$bin/lfh-record" "${common[@]}" --id "$1" -o "$dir/r$1.mcap" --duration 60 2> "$dir/rec$1.log" &
  local rec=$!
  pids+=("$rec")
  "$bin/lfh-status" "${common[@]}" --fail-stale 3 > "$dir/sup$1.out" 2> "$dir/sup$1.log" &
  local sup=$!
  pids+=("$sup")
  sleep 5
  kill -0 "$sup" 2>/dev/null || fail "the supervisor stopped on a healthy process: $(cat "$dir/sup$1.out")"
  [ ! -s "$dir/sup$1.out" ] || fail "the supervisor printed for a healthy process: $(cat "$dir/sup$1.out")"
  kill "-$2" "$rec"
  local t0=$SECONDS rc=0
  wait "$sup" || rc=$?
  [ "$rc" = 3 ] || fail "supervisor exited $rc after SIG$2 (want 3): $(cat "$dir/sup$1.out" "$dir/sup$1.log")"
  [ $((SECONDS - t0)) -le 10 ] || fail "the stale process was noticed only after $((SECONDS - t0)) s"
  grep -q "stale: record/$1 (pid $rec" "$dir/sup$1.out" || fail "the stale process was not named: $(cat "$dir/sup$1.out")"
  kill -CONT "$rec" 2>/dev/null || true
  kill -KILL "$rec" 2>/dev/null || true
}
supervised 1 STOP
supervised 2 KILL
echo "test_status_stale: passed"
