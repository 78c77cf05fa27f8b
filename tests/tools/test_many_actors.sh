#!/usr/bin/env bash
# Every actor used: eight actors on actor.work: demand for two draws a step at lag 1, named so
# that string order is not numeric order (actor10 before actor2). With the lag the draws of two
# steps are out at once (more than B in flight); each deal starts where the last one ended, so
# every actor rolls; the learner says that more actors than draws take turns; an actor waiting
# with no draw counts it in its heartbeat (idle_s, shown by lfh-status).
# Usage: test_many_actors.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
cat > "$dir/c.yaml" << YAML
experiment: many-$$
transport: {domain_id: 73}
policy: {image_size: 16, stem_channels: [8, 16], film_blocks: 1, word_dim: 16, lang_dim: 16, hidden: 64}
learner: {algorithm: grpo, groups_per_step: 2, epochs: 1, micro_batch: 32, global_batch: 64, steps: 0,
          checkpoint_every: 100, max_version_lag: 1}
actor: {suite: close_start, k: 2, max_steps: 4, seed: 3, work: demand}
YAML
cfg=(--config "$dir/c.yaml")
export LFH_TORCH_THREADS=1 OMP_NUM_THREADS=1 LP_NUM_THREADS=1
on_fail() { tail -n 5 "$dir/learner.log"; jq -c '.groups_by_actor' "$dir/metrics.jsonl" 2> /dev/null | tail -n 5; }
ids=(1 2 3 4 5 6 7 10)
"$bin/lfh-learner" "${cfg[@]}" init --scene-from "$src/tests/data/heldout_noisy_demos.mcap" --seed 3 \
  --out "$dir/init" 2> "$dir/init.log" || fail "lfh-learner init: $(tail -3 "$dir/init.log")"
# Every actor first, then the learner: its first deal already sees all of them (nothing here
# depends on it; it only keeps the test short).
for i in "${ids[@]}"; do
  "$bin/lfh-actor" "${cfg[@]}" --id "$i" > "$dir/actor$i.log" 2>&1 &
  pids+=($!)
done
for _ in $(seq 1 120); do
  [ "$("$bin/lfh-status" "${cfg[@]}" --wait 2 2> /dev/null | grep -c '^actor ')" -ge 8 ] && break
  sleep 0.5
done
"$bin/lfh-learner" "${cfg[@]}" train --init "$dir/init" --checkpoint-dir "$dir/ck" --metrics "$dir/metrics.jsonl" \
  > "$dir/learner.log" 2>&1 &
learner=$!
pids+=($learner)
steps() { if [ -s "$dir/metrics.jsonl" ]; then wc -l < "$dir/metrics.jsonl"; else echo 0; fi; }
rolled() { if [ -s "$dir/metrics.jsonl" ]; then jq -s '[.[].groups_by_actor | keys[]] | unique | length' "$dir/metrics.jsonl"; else echo 0; fi; }
for _ in $(seq 1 480); do
  [ "$(rolled)" -ge 8 ] && [ "$(steps)" -ge 8 ] && break
  kill -0 "$learner" 2> /dev/null || fail "the learner ended"
  sleep 0.5
done
[ "$(rolled)" = 8 ] || fail "$(rolled) of 8 actors rolled in $(steps) steps"
for i in "${ids[@]}"; do
  jq -se --arg a "actor$i" 'map(.groups_by_actor[$a] // 0) | add > 0' "$dir/metrics.jsonl" > /dev/null ||
    fail "actor$i never rolled a trained group"
done
# (its first deal may come before it has heard all eight: discovery is slower under load)
grep -qE "[3-8] actors on demand for [2-4] draws open: [1-6] of them wait at a time \(they take turns\)" "$dir/learner.log" ||
  fail "the learner did not say the actors take turns: $(grep -m3 -i actors "$dir/learner.log")"
# Two steps' draws in flight (B = 2, lag 1), never more, and no group came too late to train.
jq -se 'map(.work_open) | max == 4 and min >= 2' "$dir/metrics.jsonl" > /dev/null ||
  fail "draws in flight: $(jq -c .work_open "$dir/metrics.jsonl" | tr '\n' ' ')"
jq -se 'map(.lag_max) | max <= 1' "$dir/metrics.jsonl" > /dev/null || fail "a group older than the lag trained"
"$bin/lfh-status" "${cfg[@]}" --wait 2 > "$dir/status.txt" 2>&1 || true
grep -q "idle_s" "$dir/status.txt" || fail "no actor's idle time in lfh-status: $(cat "$dir/status.txt")"
echo "test_many_actors: passed (8 actors rolled in $(steps) steps)"
