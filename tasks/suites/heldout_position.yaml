suite: heldout_position
description: >
  Position perturbation: the training tasks with every object shifted from where SFT saw it.
max_steps: 40
initial_states: 50
seed: 13
jitter: 0.02
yaw_jitter: 0.3
layout:            # x, y (m, table frame), yaw (rad)
  red cube: [0.06, -0.04, 0]
  green cube: [-0.04, 0.12, 0]
  blue cube: [0.05, -0.18, 0]
  plate: [0.18, 0.16, 0]
  bowl: [0.2, -0.3, 0]
  mug: [-0.16, 0.27, 0]
tasks:
  pick_red:        {instruction: pick up the red cube}
  pick_green:      {instruction: pick up the green cube}
  red_on_plate:    {instruction: put the red cube on the plate, max_steps: 60}
  push_green_left: {instruction: push the green cube left}
  push_red_fwd:    {instruction: push the red cube forward}
