#!/usr/bin/env bash
# DDS Security (transport.security) on loopback with a test PKI this test makes
# (launch_scripts/make_pki.sh): a tiny LfH run whose learner, relabeler and actor each hold their
# own identity completes steps, and lfh-status and lfh-record (the observer identity) see it;
# a process without the PKI in the same domain discovers none of it and reads no weights; the
# actor's identity cannot publish PolicyWeights; a permissions file changed after signing stops
# a process at start, saying which file and why. Skipped (77) without openssl.
# Usage: test_security.sh BIN_DIR SOURCE_DIR
command -v openssl > /dev/null || { echo "test_security: skipped: openssl is not installed"; exit 77; }
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
bash "$src/launch_scripts/make_pki.sh" "$dir/pki" 2 > "$dir/pki.log" 2>&1 || fail "make_pki: $(tail -n 3 "$dir/pki.log")"
experiment="secure-$$"
config() {  # config FILE PKI_DIR ("" for none)
  local security=""
  [ -z "$2" ] || security=", security: {pki: $2}"
  cat > "$1" << YAML
experiment: $experiment
transport: {domain_id: 62$security}
policy: {image_size: 64, stem_channels: [16, 32, 32], film_blocks: 2, hidden: 128, log_std: -1.2, log_std_min: -3.0}
learner: {algorithm: lfh, groups_per_step: 2, epochs: 1, micro_batch: 64, global_batch: 128, steps: 0,
          checkpoint_every: 100, hindsight_timeout_s: 120}
actor: {suite: heldout_compose, k: 2, groups_per_version: 2, max_steps: 6, seed: 3}
relabeler: {mode: lfh, selection: all, backend: oracle}
YAML
}
config "$dir/secure.yaml" "$dir/pki"
config "$dir/plain.yaml" ""
secure=(--config "$dir/secure.yaml")
plain=(--config "$dir/plain.yaml")
export LFH_TORCH_THREADS=1
start() {  # start LOG CMD...: the pid in $started
  local log="$1"
  shift
  "$@" >> "$dir/$log" 2>&1 &
  started=$!
  pids+=($started)
}
steps() { [ -s "$dir/metrics.jsonl" ] && wc -l < "$dir/metrics.jsonl" || echo 0; }

# A permissions file changed after signing: a clear stop at start, before anything else.
cp -r "$dir/pki" "$dir/pki-bad"
sed -i '0,/<topic>lfh\/Status</s//<topic>lfh\/Statu5</' "$dir/pki-bad/permissions_actor.p7s"
cmp -s "$dir/pki/permissions_actor.p7s" "$dir/pki-bad/permissions_actor.p7s" && fail "the test did not change the file"
rc=0
timeout 60 "$bin/lfh-actor" "${secure[@]}" --set transport.security.pki="$dir/pki-bad" --id 9 --groups 1 \
  > "$dir/tampered.log" 2>&1 || rc=$?
[ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] || fail "an actor with tampered permissions did not stop at start (rc $rc)"
grep -q "DDS Security refused this process's identity 'actor'" "$dir/tampered.log" &&
  grep -q "pki-bad/permissions_actor.p7s" "$dir/tampered.log" && grep -qi "signature" "$dir/tampered.log" ||
  fail "the tampered permissions' stop does not say which file and why: $(tail -n 4 "$dir/tampered.log")"

# The run: every role with its own identity.
start learner.log "$bin/lfh-learner" "${secure[@]}" train --init "$src/data/base_policy" --checkpoint-dir "$dir/ck" \
  --metrics "$dir/metrics.jsonl"
learner=$started
start recorder.log "$bin/lfh-record" "${secure[@]}" -o "$dir/secure.mcap" --topics PolicyWeights
recorder=$started
start relabeler.log "$bin/lfh-relabeler" "${secure[@]}"
# The actor from its host's folder only (make_pki.sh's for-actor/: no key that could sign or
# publish weights).
start actor.log "$bin/lfh-actor" "${secure[@]}" --set transport.security.pki="$dir/pki/for-actor" --id 1
# A stranger without certificates, in the same domain, listening from the start.
start stranger-rec.log "$bin/lfh-record" "${plain[@]}" -o "$dir/stranger.mcap" --topics PolicyWeights,TrajectoryGroup
stranger=$started
for _ in $(seq 1 360); do
  [ "$(steps)" -ge 2 ] && break
  kill -0 "$learner" 2> /dev/null || fail "the secure learner ended: $(tail -n 5 "$dir/learner.log")"
  sleep 0.5
done
[ "$(steps)" -ge 2 ] || fail "the secure run made no 2 steps in 180 s: $(tail -n 3 "$dir/learner.log")"
jq -se 'all(.relabel.missing == null)' "$dir/metrics.jsonl" > /dev/null ||
  fail "relabeler answers went missing in the secure run: $(jq -c .relabel "$dir/metrics.jsonl")"

"$bin/lfh-status" "${secure[@]}" --wait 3 > "$dir/status-secure.txt" 2>&1 || true
for role in learner actor relabeler; do
  grep -q "$role" "$dir/status-secure.txt" || fail "secure lfh-status does not list the $role: $(cat "$dir/status-secure.txt")"
done
"$bin/lfh-status" "${plain[@]}" --wait 3 > "$dir/status-plain.txt" 2>&1 || true
! grep -Eq "^(learner|actor|relabeler) " "$dir/status-plain.txt" ||
  fail "a process without certificates sees the secure run: $(cat "$dir/status-plain.txt")"

# The actor's identity may not publish PolicyWeights: replaying the recorded weights as it is refused.
kill -INT "$learner" "$recorder"
wait "$recorder" || true
kill -INT "$stranger"
wait "$stranger" || true
rc=0
timeout 60 "$bin/lfh-replay" "${secure[@]}" --set transport.security.identity=actor "$dir/secure.mcap" \
  > "$dir/replay-actor.log" 2>&1 || rc=$?
[ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] || fail "the actor's identity published PolicyWeights (rc $rc)"
grep -q "identity 'actor' may not publish lfh/PolicyWeights" "$dir/replay-actor.log" ||
  fail "the refused replay does not say why: $(tail -n 3 "$dir/replay-actor.log")"

# What each recorder got: the secure one (the observer identity) the weights, the stranger nothing.
grep -Eq "closed .*secure.mcap: [1-9][0-9]* messages" "$dir/recorder.log" ||
  fail "the secure recorder recorded no weights: $(tail -n 2 "$dir/recorder.log")"
grep -Eq "closed .*stranger.mcap: 0 messages" "$dir/stranger-rec.log" ||
  fail "a recorder without certificates got samples of the secure run: $(tail -n 2 "$dir/stranger-rec.log")"
echo "test_security: passed ($(steps) steps)"
