#!/usr/bin/env bash
# lfh-robot-actor on the sim backend with terminal rewards, feeding a real learner: the person
# (this script, on the actor's stdin) resets and judges episode 1 a success; an emergency stop
# mid-episode 2 aborts it (kept under aborted/, rolled again, reset refused until released); the
# actor is killed (SIGKILL) and restarted on the same folder and resumes the group at episode 2
# with the reward already given; episode 2 is judged a failure, corrected twice before
# publication. The arm moves only when the person asks: after each episode and after the stop
# it stays where it was until 'h y' (Move home, confirmed). A sim actor feeds the same learner at the same time: the learner's step holds one
# group of each, robot0's success 0.5 (the person's rewards) told apart from actor1's; the VLM
# relabeler backend (against lfh-vlm-stub) relabels the robot's group and the learner trains its
# hindsight group; lfh-status lists the robot actor and lfh-record records both groups.
# Usage: test_robot_actor.sh BIN_DIR SOURCE_DIR
source "$(dirname "${BASH_SOURCE[0]}")/../support/shell.sh"
on_fail() { echo "--- actor log:"; tail -n 25 "$dir/actor.log"; }
cat > "$dir/c.yaml" << YAML
experiment: robot-$$
transport: {domain_id: 57}
learner: {algorithm: lfh, groups_per_step: 2, epochs: 1, micro_batch: 64, global_batch: 128, steps: 1,
          checkpoint_every: 100, max_version_lag: 1}
actor: {suite: heldout_compose_hard, seed: 5, k: 2, groups_per_version: 1, max_steps: 6}
robot: {backend: sim, k: 2, episode_s: 3, sim_speed: 1, reward: terminal, dir: $dir/robot, safety: {watchdog_s: 2}}
YAML
cfg=(--config "$dir/c.yaml")
export LFH_TORCH_THREADS=1
# The lab's relabeler: the VLM backend, against a scripted OpenAI-compatible server.
cat > "$dir/vlm.json" << 'JSON'
{"rules": [
  {"contains": "Instruction: \"push the blue cube right\"", "content": "<think>it moved right</think><answer>yes</answer>"},
  {"contains": "told: \"pick up the blue cube\"", "content": "<think>the cube slid right</think><final>push the blue cube right</final>"}
]}
JSON
"$bin/lfh-vlm-stub" --script "$dir/vlm.json" --port 0 > "$dir/vlm.out" 2> "$dir/vlm.log" &
pids+=($!)
for _ in $(seq 1 100); do grep -q listening "$dir/vlm.out" && break; sleep 0.1; done
vlm_url=$(sed -n 's/^listening on //p' "$dir/vlm.out")
[ -n "$vlm_url" ] || fail "lfh-vlm-stub did not start: $(cat "$dir/vlm.log")"
"$bin/lfh-relabeler" "${cfg[@]}" --set relabeler.backend=openai --set "relabeler.openai.base_url=$vlm_url" \
  --set relabeler.selection=all > "$dir/relabeler.log" 2>&1 &
pids+=($!)
"$bin/lfh-learner" "${cfg[@]}" train --init "$src/data/base_policy" --checkpoint-dir "$dir/ck" \
  --metrics "$dir/metrics.jsonl" > "$dir/learner.log" 2>&1 &
learner=$!
pids+=($learner)
"$bin/lfh-actor" "${cfg[@]}" --id 1 > "$dir/sim_actor.log" 2>&1 &
pids+=($!)
"$bin/lfh-record" "${cfg[@]}" --topics TrajectoryGroup -o "$dir/groups.mcap" > "$dir/record.log" 2>&1 &
recorder=$!
pids+=($recorder)

start_actor() {
  rm -f "$dir/keys"
  mkfifo "$dir/keys"
  "$bin/lfh-robot-actor" "${cfg[@]}" < "$dir/keys" >> "$dir/actor.log" 2>&1 &
  actor=$!
  pids+=($actor)
  exec 7> "$dir/keys"  # held open: the actor's stdin stays open between key presses
}
count() { grep -c -- "$1" "$dir/actor.log" || true; }
# await PATTERN N SECONDS: until the actor's log holds PATTERN N times.
await() {
  for _ in $(seq 1 $(($3 * 4))); do
    [ "$(count "$1")" -ge "$2" ] && return 0
    kill -0 "$actor" 2> /dev/null || fail "the actor ended while waiting for '$1'"
    sleep 0.25
  done
  fail "no '$1' (x$2) within $3 s"
}
press() { echo "$1" >&7; }

start_actor
ready="step back, then press Reset done"  # the arm at home, the scene to arrange
away="the arm is away from its home pose"
await "$ready" 1 120
press r
await "episode 1 over" 1 60
[ -s "$dir/robot/pending/ep0/video.mp4" ] || fail "episode 1 has no video for the person"
codec=$(ffprobe -v error -select_streams v:0 -show_entries stream=codec_name,pix_fmt -of csv=p=0 "$dir/robot/pending/ep0/video.mp4")
[ "$codec" = "h264,yuv420p" ] || fail "the person's video is '$codec', not H.264 yuv420p (what browsers play)"
[ -f "$dir/robot/pending/ep0/sim_verdict" ] || fail "the sim backend wrote no verdict for the rehearsal"
press s
await "$away" 1 60  # the reward moved nothing: the arm is where the episode left it
[ -f "$dir/robot/pending/ep0/reward.json" ] || fail "the reward of episode 1 is not on disk before episode 2"
group=$(jq -r .group_id "$dir/robot/pending/group.json")
press r  # refused: the arm moves home only when asked
await "Move home first" 1 10
press h  # refused: not confirmed
await "needs your confirmation" 1 10
press "h y"
await "the arm is home" 1 30
await "$ready" 2 30

# Emergency stop mid-episode: aborted, kept aside, rolled again after release and homing.
press r
await "episode 2 running" 1 30
sleep 1  # (the arm has moved, most often: the prompt after the release says where it is either way)
press e
await "EMERGENCY STOP engaged" 1 30
await "aborted (emergency stop)" 1 30
[ "$(ls "$dir/robot/aborted" | wc -l)" -eq 1 ] || fail "the aborted episode is not under aborted/"
press r  # refused while the stop is engaged
await "release it first" 1 10
press x
# Released: the arm stays where the stop left it, and the prompt says so (on a loaded host the
# stop may come before the arm left its home pose).
if grep -q "aborted: emergency stop, the arm away from its home pose" "$dir/actor.log"; then
  await "$away" 2 30
else
  grep -q "aborted: emergency stop, the arm at its home pose" "$dir/actor.log" ||
    fail "the abort's log line does not say where the arm is"
  await "$ready" 3 30
fi

# The actor dies mid-group; a restart resumes the same group at episode 2.
kill -KILL "$actor"
wait "$actor" 2> /dev/null || true
exec 7>&-
ready_before=$(count "$ready")
start_actor
await "resuming group $group (1 of 2 episodes on disk" 1 120
await "$ready" $((ready_before + 1)) 60
press r
await "episode 2 over" 1 60
press f
await "group complete, rewards \[1,0\]" 1 30
press "s 2"  # a correction before publication...
await "group complete, rewards \[1,1\]" 1 30
press "f 2"  # ...and back
await "group complete, rewards \[1,0\]" 2 30
"$bin/lfh-status" "${cfg[@]}" > "$dir/status.txt" 2>&1 || true
grep -q "^actor  *robot0 " "$dir/status.txt" || fail "lfh-status does not list the robot actor: $(cat "$dir/status.txt")"
press p
await "published group $group" 1 30
[ -d "$dir/robot/published/$group" ] || fail "the published group's episodes are not kept"

for _ in $(seq 1 240); do
  [ -s "$dir/metrics.jsonl" ] && break
  kill -0 "$learner" 2> /dev/null || fail "the learner ended: $(tail -n 5 "$dir/learner.log")"
  sleep 0.5
done
[ -s "$dir/metrics.jsonl" ] || fail "the learner made no step from the robot's group: $(tail -n 5 "$dir/learner.log")"
jq -e '[.hindsight[] | select(.instruction == "pick up the blue cube" and .hindsight == "push the blue cube right")] | length >= 1' \
  "$dir/metrics.jsonl" > /dev/null ||
  fail "the VLM relabeler's answer to the robot's group did not reach the learner: $(jq -c '{relabel, hindsight}' "$dir/metrics.jsonl")"
jq -e '.train_success_by_actor.robot0 == 0.5 and .groups_by_actor == {"actor1": 1, "robot0": 1} and .rollouts == 4' "$dir/metrics.jsonl" > /dev/null ||
  fail "the learner's step is not the person's rewards: $(jq -c '{train_success, train_success_by_actor, groups_by_actor, rollouts}' "$dir/metrics.jsonl")"
kill -INT "$recorder"
wait "$recorder" || true
grep -q "closed .*groups.mcap: [2-9][0-9]* messages" "$dir/record.log" ||
  fail "lfh-record did not record the robot's and the sim actor's groups: $(tail -n 2 "$dir/record.log")"
echo "test_robot_actor: ok (group $group: resumed after SIGKILL, an e-stopped episode aborted, rewards [1, 0] trained beside a sim actor's group, the VLM backend's relabel trained)"
