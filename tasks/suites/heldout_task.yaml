suite: heldout_task
description: >
  Task perturbation: the training scene and layout, new goals. New compositions of known
  words (green cube + on the plate, red cube + left) and goals on objects SFT only had as
  distractors (blue cube, bowl), so a failed attempt often still achieves a trained sub-skill.
max_steps: 60
initial_states: 50
seed: 12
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
  pick_blue:         {instruction: pick up the blue cube, max_steps: 40}
  green_on_plate:    {instruction: put the green cube on the plate}
  red_in_bowl:       {instruction: put the red cube in the bowl}
  push_red_left:     {instruction: push the red cube left, max_steps: 40}
  push_blue_fwd:     {instruction: push the blue cube forward, max_steps: 40}
  red_near_blue:     {instruction: move the red cube near the blue cube}
