#!/usr/bin/env bash
# The robot actor's page in a real browser: headless chromium (Debian's) driven over CDP by
# tests/npm/person.mjs presses the emergency stop mid-episode, then gives every episode of a group the
# sim's verdict through Reset done / Success / Failure, corrects the first with its flip button
# and publishes the group; a learner trains on it, and its step's train_success must be the mean
# of the rewards the browser gave (one of them flipped, so they are never all equal).
# Skipped (77) without chromium or tests/npm's node_modules.
# Usage: test_robot_page.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
[ -x /usr/bin/chromium ] || { echo "test_robot_page: no /usr/bin/chromium (install_deps.sh installs it)"; exit 77; }
[ -d "$src/tests/npm/node_modules/puppeteer-core" ] || { echo "test_robot_page: no puppeteer-core (npm ci in tests/npm)"; exit 77; }
on_fail() { tail -n 20 "$dir/actor.log"; }
cat > "$dir/c.yaml" << YAML
experiment: robotpage-$$
transport: {domain_id: 58}
learner: {algorithm: grpo, groups_per_step: 1, epochs: 1, micro_batch: 64, global_batch: 128, steps: 1,
          checkpoint_every: 100}
actor: {suite: heldout_compose_hard, seed: 2}
robot: {backend: sim, k: 2, episode_s: 3, sim_speed: 1, reward: web, page_port: 0, dir: $dir/robot,
        safety: {watchdog_s: 2}}
YAML
cfg=(--config "$dir/c.yaml")
export LFH_TORCH_THREADS=1
"$bin/lfh-learner" "${cfg[@]}" train --init "$src/data/base_policy" --checkpoint-dir "$dir/ck" \
  --metrics "$dir/metrics.jsonl" > "$dir/learner.log" 2>&1 &
pids+=($!)
"$bin/lfh-robot-actor" "${cfg[@]}" > "$dir/actor.log" 2>&1 &
actor=$!
pids+=($actor)
for _ in $(seq 1 240); do
  [ -s "$dir/robot/page_port" ] && break
  kill -0 "$actor" 2> /dev/null || fail "the robot actor ended"
  sleep 0.5
done
port=$(cat "$dir/robot/page_port")
rewards=$(cd "$src/tests/npm" && node person.mjs "http://127.0.0.1:$port/" "$dir/robot" --estop "$dir/estop.png" \
  --groups 1 --flip-first | tail -n 1) || fail "the browser's person failed"
[ "$(ls "$dir/robot/aborted" | wc -l)" -eq 1 ] || fail "the e-stopped episode is not under aborted/"
grep -q "aborted: emergency stop" "$dir/actor.log" || fail "the actor did not log the aborted episode"
want=$(echo "$rewards" | jq 'add / length')
for _ in $(seq 1 240); do
  [ -s "$dir/metrics.jsonl" ] && break
  sleep 0.5
done
[ -s "$dir/metrics.jsonl" ] || fail "the learner made no step from the page's group: $(tail -n 5 "$dir/learner.log")"
jq -e --argjson want "$want" '.train_success == $want and .groups_by_actor.robot0 == 1' "$dir/metrics.jsonl" > /dev/null ||
  fail "the learner trained $(jq -c '{train_success, groups_by_actor}' "$dir/metrics.jsonl"), the page gave $rewards"
echo "test_robot_page: ok (rewards $rewards clicked in chromium reached the learner; the e-stopped episode aborted)"
