suite: heldout_compose_hard
description: >
  The weak-start regime of the paper: the held-out compositions of heldout_compose on which
  the shipped base policy (data/base_policy) is near zero (0-1 of 16 frozen episodes each,
  docs/RESULTS.md), in the same scene and layouts. The three it already does some of the time
  (the red cube pushed left, near the blue cube, in the bowl) are left out, so GRPO starts with
  groups that are almost all failures, which is where hindsight is meant to help.
max_steps: 40
initial_states: 50
seed: 22
jitter: 0.02
yaw_jitter: 0.3
layout:            # x, y (m, table frame), yaw (rad): pretrain's
  red cube: [0.0, 0.0, 0]
  green cube: [0.0, 0.14, 0]
  blue cube: [0.0, -0.14, 0]
  plate: [0.17, 0.2, 0]
  bowl: [0.17, -0.2, 0]
  mug: [-0.15, 0.25, 0]
tasks:
  pick_blue:        {instruction: pick up the blue cube}
  push_green_back:  {instruction: push the green cube back}
  push_blue_right:  {instruction: push the blue cube right}
  push_bowl_left:   {instruction: push the bowl left}
  green_on_plate:   {instruction: put the green cube on the plate, max_steps: 60}
