suite: train
description: >
  The SFT tasks. Only the red and green cubes are ever moved; the blue cube, the bowl and the
  mug are distractors, so the held-out suites can ask for them.
max_steps: 40
initial_states: 50
seed: 11
jitter: 0.02
yaw_jitter: 0.3
layout:            # x, y (m, table frame), yaw (rad)
  red cube: [0.0, 0.0, 0]
  green cube: [0.0, 0.14, 0]
  blue cube: [0.0, -0.14, 0]
  plate: [0.17, 0.2, 0]
  bowl: [0.17, -0.2, 0]
  mug: [-0.15, 0.25, 0]
tasks:
  pick_red:        {instruction: pick up the red cube}
  pick_green:      {instruction: pick up the green cube}
  red_on_plate:    {instruction: put the red cube on the plate, max_steps: 60}
  push_green_left: {instruction: push the green cube left}
  push_red_fwd:    {instruction: push the red cube forward}
