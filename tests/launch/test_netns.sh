#!/usr/bin/env bash
# Three hosts without multicast: network namespaces this test makes (a bridge in a fourth
# "switch" namespace, a veth pair per host, addresses inside the namespaces only), the learner
# and the relabeler on host 1, one actor (a shard of the draws) on each of hosts 2 and 3. Every
# process reads the same config — the hosts list and `interface: auto` — and binds to its own
# host's address with the other hosts as unicast peers. Checks: learner steps complete with
# groups from both actors; lfh-status on every host lists all four processes; with host 3's
# link cut, the learner's wait message names the silent actor; everything stops on SIGINT.
# Needs root (ip netns); exits 77 (ctest: skipped) with the reason where it cannot run.
# Usage: test_netns.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
skip() { echo "test_netns: SKIPPED: $*"; exit 77; }
[ "$(id -u)" = 0 ] || skip "needs root to make network namespaces (run ctest as root)"
command -v ip > /dev/null || skip "no 'ip' command (iproute2)"
tag="$$"
sw="lfhsw$tag"
ip netns add "$sw" 2> /dev/null || skip "cannot create a network namespace here (ip netns add failed)"
on_exit() {
  for h in 1 2 3; do ip netns del "lfh$h$tag" 2> /dev/null || true; done
  ip netns del "$sw" 2> /dev/null || true
}
in_sw() { ip netns exec "$sw" "$@"; }
on() { local h="$1"; shift; ip netns exec "lfh$h$tag" "$@"; }

in_sw ip link add br0 type bridge
in_sw ip link set br0 up
for h in 1 2 3; do
  ip netns add "lfh$h$tag"
  # Short names (15 characters at most), unique while both ends still sit in this namespace.
  ip link add "h$h$tag" type veth peer name "s$h$tag"
  ip link set "h$h$tag" netns "lfh$h$tag"
  ip link set "s$h$tag" netns "$sw"
  in_sw ip link set "s$h$tag" master br0
  in_sw ip link set "s$h$tag" up
  on "$h" ip link set lo up
  on "$h" ip addr add "10.231.$((tag % 200)).$h/24" dev "h$h$tag"
  on "$h" ip link set "h$h$tag" up
done
net="10.231.$((tag % 200))"

# One config for every host: the hosts and `interface: auto`; nothing per host.
cat > "$dir/c.yaml" <<EOF
experiment: netns
transport:
  domain_id: 61
  hosts: [$net.1, $net.2, $net.3]
  interface: auto
policy: {image_size: 64, stem_channels: [16, 32, 32], film_blocks: 2, hidden: 128, log_std: -1.2, log_std_min: -3.0}
learner: {algorithm: lfh, groups_per_step: 2, epochs: 1, micro_batch: 64, global_batch: 128, steps: 0,
          checkpoint_every: 100, hindsight_timeout_s: 20}
actor: {suite: heldout_compose, k: 2, groups_per_version: 1, max_steps: 6, seed: 3, shard_count: 2}
relabeler: {mode: lfh, selection: all, backend: oracle}
EOF
cfg=(--config "$dir/c.yaml")
start() {  # start HOST LOG CMD...
  local h="$1" log="$2"
  shift 2
  ip netns exec "lfh$h$tag" env LFH_TORCH_THREADS=1 "$@" > "$dir/$log" 2>&1 &
  pids+=($!)
}
start 1 learner.log "$bin/lfh-learner" "${cfg[@]}" train --init "$src/data/base_policy" --checkpoint-dir "$dir/ck" \
  --metrics "$dir/metrics.jsonl"
start 1 relabeler.log "$bin/lfh-relabeler" "${cfg[@]}"
start 2 actor1.log "$bin/lfh-actor" "${cfg[@]}" --id 1 --set actor.shard_index=0
start 3 actor2.log "$bin/lfh-actor" "${cfg[@]}" --id 2 --set actor.shard_index=1

steps() { [ -s "$dir/metrics.jsonl" ] && wc -l < "$dir/metrics.jsonl" || echo 0; }
for _ in $(seq 1 180); do
  [ "$(steps)" -ge 2 ] && break
  for p in "${pids[@]}"; do kill -0 "$p" 2> /dev/null || fail "a process ended: $(tail -n 5 "$dir"/*.log)"; done
  sleep 1
done
[ "$(steps)" -ge 2 ] || fail "no two learner steps in 180 s: $(tail -n 8 "$dir/learner.log")"
grep -q "transport: interface $net.1 " "$dir/learner.log" || fail "the learner did not bind to host 1's address: $(head -5 "$dir/learner.log")"
grep -q "transport: interface $net.3 " "$dir/actor2.log" || fail "actor 2 did not bind to host 3's address"
# Both actors' groups reached the learner across the bridge: at lag 0 each rolls one group per
# version, so two steps of two groups each need both.
for a in actor1 actor2; do
  grep -q "\] group 1 " "$dir/$a.log" || fail "$a did not roll a group per version: $(tail -n 5 "$dir/$a.log")"
done

# lfh-status on every host sees every process of the experiment.
for h in 1 2 3; do
  on "$h" "$bin/lfh-status" "${cfg[@]}" --wait 4 > "$dir/status$h.txt" 2> /dev/null || true
  for who in "learner" "relabeler" "actor +1 " "actor +2 "; do
    grep -Eq "^$who" "$dir/status$h.txt" || fail "lfh-status on host $h does not list '$who': $(cat "$dir/status$h.txt")"
  done
done

# Cut host 3's link: the learner waits for actor 2's share and says so, by name.
in_sw ip link set "s3$tag" down
before=$(wc -l < "$dir/learner.log")
for _ in $(seq 1 60); do
  tail -n +"$before" "$dir/learner.log" | grep -q "waiting for groups.*actor2 SILENT" && break
  sleep 1
done
tail -n +"$before" "$dir/learner.log" | grep "waiting for groups.*actor2 SILENT" ||
  fail "the learner's wait message does not name the silent actor: $(tail -n 5 "$dir/learner.log")"

for p in "${pids[@]}"; do kill -INT "$p" 2> /dev/null || true; done
for p in "${pids[@]}"; do
  for _ in $(seq 1 30); do kill -0 "$p" 2> /dev/null || break; sleep 1; done
  kill -0 "$p" 2> /dev/null && fail "process $p still running 30 s after SIGINT"
done
pids=()
echo "test_netns: passed ($(steps) learner steps across three namespaces)"
