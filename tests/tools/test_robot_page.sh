#!/usr/bin/env bash
# The robot actor's page in a real browser: headless chromium (Debian's) driven over CDP by
# tests/npm/person.mjs. The page needs its token (every request but the emergency stop, which
# anyone may press); the person presses the stop mid-episode (Reset done and Move home refused
# until released, the arm left where it stopped), then for every episode of a group brings the
# arm home (Move home, confirmed on the page), clicks Reset done, watches the episode's H.264
# video play, and gives the sim's verdict; the live views advance while the arm waits; a key
# pressed when it can do nothing is answered with the reason. The first reward is corrected with
# its flip button and the group published; a learner trains on it, and its step's train_success
# must be the mean of the rewards the browser gave. In the first judged episode the person takes
# the arm over with the keyboard (t, an arrow, t), and those steps are the person's. Then the
# actor is killed and the page must say loudly that it is not answering.
# Skipped (77) without chromium or tests/npm's node_modules.
# Usage: test_robot_page.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
[ -x /usr/bin/chromium ] || { echo "test_robot_page: no /usr/bin/chromium (install_deps.sh installs it)"; exit 77; }
[ -d "$src/tests/npm/node_modules/puppeteer-core" ] || { echo "test_robot_page: no puppeteer-core (npm ci in tests/npm)"; exit 77; }
on_fail() { tail -n 20 "$dir/actor.log"; cat "$dir/person.err" 2> /dev/null || true; }
cat > "$dir/c.yaml" << YAML
experiment: robotpage-$$
transport: {domain_id: 58}
learner: {algorithm: grpo, groups_per_step: 1, epochs: 1, micro_batch: 64, global_batch: 128, steps: 1,
          checkpoint_every: 100}
actor: {suite: heldout_compose_hard, seed: 2}
robot: {backend: sim, k: 2, episode_s: 6, sim_speed: 1, reward: web, page_port: 0, dir: $dir/robot,
        safety: {watchdog_s: 5}}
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
  [ -s "$dir/robot/page_url" ] && break
  kill -0 "$actor" 2> /dev/null || fail "the robot actor ended"
  sleep 0.5
done
url=$(cat "$dir/robot/page_url")
[ "$(stat -c %a "$dir/robot/page_url")" = 600 ] || fail "page_url (it holds the token) is readable by others"
grep -q "robot page: $url" "$dir/actor.log" || fail "the actor did not print the page's URL with its token"
base="${url%%\?*}" token="${url##*token=}"
code() { curl -s -o /dev/null -w '%{http_code}' "$@"; }
# The token: required everywhere under /api/ but the stop.
[ "$(code "${base}api/state")" = 403 ] || fail "the state is served without the token"
[ "$(code -H "X-LFH-Token: 0123456789abcdef0123456789abcdef" "${base}api/state")" = 403 ] || fail "a wrong token is taken"
[ "$(code -X POST -d "" "${base}api/reset_done")" = 403 ] || fail "Reset done is taken without the token"
[ "$(code -H "X-LFH-Token: $token" "${base}api/state")" = 200 ] || fail "the state is refused with the token"
[ "$(code -X POST -d "" "${base}api/estop")" = 200 ] || fail "the emergency stop needs a token (anyone must be able to stop)"
curl -s -H "X-LFH-Token: $token" "${base}api/state" | jq -e '.estop == true' > /dev/null || fail "the stop did not engage"
[ "$(code -X POST -d "" "${base}api/release")" = 403 ] || fail "the stop is released without the token"
[ "$(code -X POST -d "" -H "X-LFH-Token: $token" "${base}api/release")" = 200 ] || fail "the release with the token is refused"

(cd "$src/tests/npm" && exec node person.mjs "$url" "$dir/robot" --estop "$dir/estop.png" --checks --groups 1 \
  --flip-first --take-over --then-offline > "$dir/person.out" 2> "$dir/person.err") &
person=$!
pids+=($person)
for _ in $(seq 1 1200); do
  [ -s "$dir/person.out" ] && break
  kill -0 "$person" 2> /dev/null || fail "the browser's person failed"
  sleep 0.5
done
rewards=$(head -n 1 "$dir/person.out")
[ -n "$rewards" ] || fail "the browser's person gave no rewards"
[ "$(ls "$dir/robot/aborted" | wc -l)" -eq 1 ] || fail "the e-stopped episode is not under aborted/"
grep -q "aborted: emergency stop" "$dir/actor.log" || fail "the actor did not log the aborted episode"
grep -q "episode 1/2 of .* ended (.*, [1-9][0-9]* steps by the person)" "$dir/actor.log" ||
  fail "the person's intervention in episode 1 left no human steps: $(grep 'ended (' "$dir/actor.log")"
want=$(echo "$rewards" | jq 'add / length')
for _ in $(seq 1 240); do
  [ -s "$dir/metrics.jsonl" ] && break
  sleep 0.5
done
[ -s "$dir/metrics.jsonl" ] || fail "the learner made no step from the page's group: $(tail -n 5 "$dir/learner.log")"
jq -e --argjson want "$want" '.train_success == $want and .groups_by_actor.robot0 == 1' "$dir/metrics.jsonl" > /dev/null ||
  fail "the learner trained $(jq -c '{train_success, groups_by_actor}' "$dir/metrics.jsonl"), the page gave $rewards"
# The actor goes away: the page says so.
kill -KILL "$actor"
wait "$person" || fail "the page did not say the actor is unreachable"
grep -q "offline shown" "$dir/person.out" || fail "the person saw no offline banner"
echo "test_robot_page: ok (rewards $rewards clicked in chromium reached the learner; the e-stopped episode aborted; the video played; the token held)"
