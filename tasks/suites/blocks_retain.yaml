# Made by `lfh-suite split` (tasks/split.hpp): change the split, not this file.
suite: blocks_retain
scene: blocks
description: >
  Pretrained goals across the verbs, evaluated beside every checkpoint to measure forgetting.
max_steps: 40
initial_states: 50
seed: 41
jitter: 0.02
yaw_jitter: 0.3
tasks:
  pick_yellow_block:  # retain
    instruction: pick up the yellow block
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], yellow block: [0.110, -0.065, 0.0]}
  push_green_block_forward:  # retain
    instruction: push the green block forward
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red cube: [0.000, 0.000, 0.0], yellow block: [0.000, -0.130, 0.0]}
  push_purple_cube_left:  # retain
    instruction: push the purple cube left
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red block: [0.110, 0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  yellow_block_on_plate:  # retain
    instruction: put the yellow block on the plate
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, -0.130, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], yellow block: [0.000, 0.130, 0.0]}
  green_block_in_bowl:  # retain
    instruction: put the green block in the bowl
    max_steps: 60
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], yellow block: [0.000, 0.000, 0.0]}
  red_block_near_green_cube:  # retain
    instruction: move the red block near the green cube
    max_steps: 60
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red block: [0.000, 0.130, 0.0]}
