# Made by `lfh-suite split` (tasks/split.hpp): change the split, not this file.
suite: blocks_pretrain
scene: blocks
description: >
  The blocks world's pretraining, the analogue of a VLA's: every goal of its seven pretrained
  objects except the held-out suites' novel pairings; three objects are never named.
max_steps: 40
initial_states: 100
seed: 32
jitter: 0.02
yaw_jitter: 0.3
tasks:
  pick_red_cube:  # pretrain
    instruction: pick up the red cube
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.000, 0.000, 0.0], yellow block: [0.110, -0.065, 0.0]}
  push_red_cube_right:  # pretrain
    instruction: push the red cube right
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red cube: [0.110, -0.065, 0.0]}
  push_red_cube_forward:  # pretrain
    instruction: push the red cube forward
    layout: {bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red block: [0.000, 0.130, 0.0], red cube: [0.110, 0.065, 0.0], yellow block: [0.000, 0.000, 0.0]}
  push_red_cube_back:  # pretrain
    instruction: push the red cube back
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.110, 0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  red_cube_on_plate:  # pretrain
    instruction: put the red cube on the plate
    max_steps: 60
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, -0.065, 0.0], red cube: [0.000, 0.130, 0.0]}
  red_cube_near_red_block:  # pretrain
    instruction: move the red cube near the red block
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, 0.000, 0.0], red cube: [0.000, -0.130, 0.0], yellow block: [0.000, 0.130, 0.0]}
  red_cube_near_green_cube:  # pretrain
    instruction: move the red cube near the green cube
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], green cube: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.110, 0.065, 0.0], yellow block: [0.000, 0.000, 0.0]}
  red_cube_near_blue_cube:  # pretrain
    instruction: move the red cube near the blue cube
    max_steps: 60
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, -0.065, 0.0], red cube: [0.000, 0.000, 0.0]}
  red_cube_near_yellow_block:  # pretrain
    instruction: move the red cube near the yellow block
    max_steps: 60
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red cube: [0.000, 0.000, 0.0], yellow block: [0.000, -0.130, 0.0]}
  red_cube_near_purple_cube:  # pretrain
    instruction: move the red cube near the purple cube
    max_steps: 60
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.000, 0.0], red cube: [0.000, 0.130, 0.0]}
  push_red_block_left:  # pretrain
    instruction: push the red block left
    layout: {blue cube: [0.000, 0.130, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, 0.065, 0.0], red cube: [0.000, 0.000, 0.0], yellow block: [0.000, -0.130, 0.0]}
  push_red_block_forward:  # pretrain
    instruction: push the red block forward
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, -0.130, 0.0], red cube: [0.110, -0.065, 0.0]}
  push_red_block_back:  # pretrain
    instruction: push the red block back
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], green cube: [0.000, -0.130, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, 0.065, 0.0], yellow block: [0.000, 0.000, 0.0]}
  red_block_on_plate:  # pretrain
    instruction: put the red block on the plate
    max_steps: 60
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, -0.065, 0.0], yellow block: [0.000, 0.130, 0.0]}
  red_block_in_bowl:  # pretrain
    instruction: put the red block in the bowl
    max_steps: 60
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red block: [0.000, -0.130, 0.0], red cube: [0.000, 0.130, 0.0]}
  red_block_near_red_cube:  # pretrain
    instruction: move the red block near the red cube
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, -0.130, 0.0], red cube: [0.000, 0.000, 0.0], yellow block: [0.110, 0.065, 0.0]}
  red_block_near_green_cube:  # pretrain
    instruction: move the red block near the green cube
    max_steps: 60
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red block: [0.000, 0.130, 0.0]}
  red_block_near_green_block:  # pretrain
    instruction: move the red block near the green block
    max_steps: 60
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red block: [0.110, 0.065, 0.0]}
  red_block_near_blue_cube:  # pretrain
    instruction: move the red block near the blue cube
    max_steps: 60
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, -0.065, 0.0], red cube: [0.000, 0.000, 0.0]}
  red_block_near_yellow_block:  # pretrain
    instruction: move the red block near the yellow block
    max_steps: 60
    layout: {blue cube: [0.000, 0.130, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red block: [0.110, 0.065, 0.0], yellow block: [0.110, -0.065, 0.0]}
  red_block_near_purple_cube:  # pretrain
    instruction: move the red block near the purple cube
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red block: [0.000, 0.000, 0.0], red cube: [0.110, 0.065, 0.0]}
  push_green_cube_left:  # pretrain
    instruction: push the green cube left
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red block: [0.110, -0.065, 0.0]}
  push_green_cube_right:  # pretrain
    instruction: push the green cube right
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, -0.130, 0.0], yellow block: [0.110, -0.065, 0.0]}
  push_green_cube_forward:  # pretrain
    instruction: push the green cube forward
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, -0.130, 0.0], yellow block: [0.000, 0.130, 0.0]}
  push_green_cube_back:  # pretrain
    instruction: push the green cube back
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], green cube: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], yellow block: [0.000, -0.130, 0.0]}
  green_cube_near_red_cube:  # pretrain
    instruction: move the green cube near the red cube
    max_steps: 60
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], green cube: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.110, 0.065, 0.0]}
  green_cube_near_green_block:  # pretrain
    instruction: move the green cube near the green block
    max_steps: 60
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], yellow block: [0.110, 0.065, 0.0]}
  green_cube_near_blue_cube:  # pretrain
    instruction: move the green cube near the blue cube
    max_steps: 60
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red block: [0.000, 0.000, 0.0]}
  green_cube_near_yellow_block:  # pretrain
    instruction: move the green cube near the yellow block
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red block: [0.110, 0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  green_cube_near_purple_cube:  # pretrain
    instruction: move the green cube near the purple cube
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], green cube: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, 0.065, 0.0], red block: [0.000, -0.130, 0.0]}
  push_green_block_left:  # pretrain
    instruction: push the green block left
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red block: [0.110, 0.065, 0.0], red cube: [0.000, -0.130, 0.0]}
  push_green_block_forward:  # pretrain
    instruction: push the green block forward
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red cube: [0.000, 0.000, 0.0], yellow block: [0.000, -0.130, 0.0]}
  push_green_block_back:  # pretrain
    instruction: push the green block back
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red cube: [0.000, -0.130, 0.0]}
  green_block_in_bowl:  # pretrain
    instruction: put the green block in the bowl
    max_steps: 60
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], yellow block: [0.000, 0.000, 0.0]}
  green_block_near_red_cube:  # pretrain
    instruction: move the green block near the red cube
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, 0.130, 0.0], red cube: [0.110, 0.065, 0.0]}
  green_block_near_red_block:  # pretrain
    instruction: move the green block near the red block
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red block: [0.000, -0.130, 0.0], yellow block: [0.110, 0.065, 0.0]}
  green_block_near_green_cube:  # pretrain
    instruction: move the green block near the green cube
    max_steps: 60
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0]}
  green_block_near_blue_cube:  # pretrain
    instruction: move the green block near the blue cube
    max_steps: 60
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red block: [0.000, 0.130, 0.0]}
  green_block_near_yellow_block:  # pretrain
    instruction: move the green block near the yellow block
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.000, 0.0], red cube: [0.000, 0.130, 0.0], yellow block: [0.110, 0.065, 0.0]}
  green_block_near_purple_cube:  # pretrain
    instruction: move the green block near the purple cube
    max_steps: 60
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.000, 0.0], yellow block: [0.110, 0.065, 0.0]}
  pick_blue_cube:  # pretrain
    instruction: pick up the blue cube
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.000, -0.130, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, 0.130, 0.0], yellow block: [0.000, 0.000, 0.0]}
  push_blue_cube_left:  # pretrain
    instruction: push the blue cube left
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red cube: [0.110, -0.065, 0.0], yellow block: [0.110, 0.065, 0.0]}
  push_blue_cube_right:  # pretrain
    instruction: push the blue cube right
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, -0.130, 0.0], yellow block: [0.110, -0.065, 0.0]}
  push_blue_cube_back:  # pretrain
    instruction: push the blue cube back
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red block: [0.000, 0.130, 0.0], red cube: [0.110, 0.065, 0.0]}
  blue_cube_in_bowl:  # pretrain
    instruction: put the blue cube in the bowl
    max_steps: 60
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, -0.130, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, 0.065, 0.0]}
  blue_cube_near_red_cube:  # pretrain
    instruction: move the blue cube near the red cube
    max_steps: 60
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red cube: [0.000, 0.130, 0.0], yellow block: [0.000, -0.130, 0.0]}
  blue_cube_near_red_block:  # pretrain
    instruction: move the blue cube near the red block
    max_steps: 60
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, 0.000, 0.0], red cube: [0.110, -0.065, 0.0]}
  blue_cube_near_green_cube:  # pretrain
    instruction: move the blue cube near the green cube
    max_steps: 60
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.000, 0.0]}
  blue_cube_near_green_block:  # pretrain
    instruction: move the blue cube near the green block
    max_steps: 60
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.000, -0.130, 0.0], yellow block: [0.000, 0.130, 0.0]}
  blue_cube_near_yellow_block:  # pretrain
    instruction: move the blue cube near the yellow block
    max_steps: 60
    layout: {blue cube: [0.000, 0.130, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.000, -0.130, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.110, -0.065, 0.0], yellow block: [0.000, 0.000, 0.0]}
  blue_cube_near_purple_cube:  # pretrain
    instruction: move the blue cube near the purple cube
    max_steps: 60
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red cube: [0.000, -0.130, 0.0]}
  pick_yellow_block:  # pretrain
    instruction: pick up the yellow block
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], yellow block: [0.110, -0.065, 0.0]}
  push_yellow_block_left:  # pretrain
    instruction: push the yellow block left
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red cube: [0.000, 0.130, 0.0], yellow block: [0.000, -0.130, 0.0]}
  push_yellow_block_right:  # pretrain
    instruction: push the yellow block right
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red block: [0.110, -0.065, 0.0], yellow block: [0.000, 0.130, 0.0]}
  push_yellow_block_forward:  # pretrain
    instruction: push the yellow block forward
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], green cube: [0.000, -0.130, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, 0.065, 0.0], yellow block: [0.000, 0.130, 0.0]}
  yellow_block_on_plate:  # pretrain
    instruction: put the yellow block on the plate
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, -0.130, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], yellow block: [0.000, 0.130, 0.0]}
  yellow_block_near_red_cube:  # pretrain
    instruction: move the yellow block near the red cube
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], green cube: [0.000, -0.130, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.000, 0.130, 0.0], yellow block: [0.000, 0.000, 0.0]}
  yellow_block_near_red_block:  # pretrain
    instruction: move the yellow block near the red block
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green cube: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, 0.000, 0.0], red cube: [0.000, -0.130, 0.0], yellow block: [0.000, 0.130, 0.0]}
  yellow_block_near_green_cube:  # pretrain
    instruction: move the yellow block near the green cube
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green cube: [0.000, -0.130, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, 0.065, 0.0], red cube: [0.000, 0.130, 0.0], yellow block: [0.000, 0.000, 0.0]}
  yellow_block_near_blue_cube:  # pretrain
    instruction: move the yellow block near the blue cube
    max_steps: 60
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, 0.065, 0.0], red block: [0.000, -0.130, 0.0], yellow block: [0.000, 0.130, 0.0]}
  yellow_block_near_purple_cube:  # pretrain
    instruction: move the yellow block near the purple cube
    max_steps: 60
    layout: {blue cube: [0.000, 0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.000, 0.0], yellow block: [0.000, -0.130, 0.0]}
  pick_purple_cube:  # pretrain
    instruction: pick up the purple cube
    layout: {bowl: [0.200, -0.220, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red block: [0.000, -0.130, 0.0], yellow block: [0.000, 0.130, 0.0]}
  push_purple_cube_left:  # pretrain
    instruction: push the purple cube left
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red block: [0.110, 0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  push_purple_cube_right:  # pretrain
    instruction: push the purple cube right
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green cube: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.000, 0.0], red cube: [0.000, 0.130, 0.0]}
  push_purple_cube_back:  # pretrain
    instruction: push the purple cube back
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red cube: [0.000, 0.130, 0.0], yellow block: [0.110, -0.065, 0.0]}
  purple_cube_on_plate:  # pretrain
    instruction: put the purple cube on the plate
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red block: [0.110, -0.065, 0.0]}
  purple_cube_in_bowl:  # pretrain
    instruction: put the purple cube in the bowl
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, 0.065, 0.0], red block: [0.110, -0.065, 0.0], yellow block: [0.000, 0.000, 0.0]}
  purple_cube_near_red_cube:  # pretrain
    instruction: move the purple cube near the red cube
    max_steps: 60
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red block: [0.000, 0.130, 0.0], red cube: [0.000, 0.000, 0.0]}
  purple_cube_near_red_block:  # pretrain
    instruction: move the purple cube near the red block
    max_steps: 60
    layout: {blue cube: [0.000, 0.130, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red block: [0.000, 0.000, 0.0], yellow block: [0.110, -0.065, 0.0]}
  purple_cube_near_green_cube:  # pretrain
    instruction: move the purple cube near the green cube
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], yellow block: [0.000, 0.130, 0.0]}
  purple_cube_near_green_block:  # pretrain
    instruction: move the purple cube near the green block
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  purple_cube_near_blue_cube:  # pretrain
    instruction: move the purple cube near the blue cube
    max_steps: 60
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], green cube: [0.000, -0.130, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0]}
  purple_cube_near_yellow_block:  # pretrain
    instruction: move the purple cube near the yellow block
    max_steps: 60
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.000, 0.0], red cube: [0.000, -0.130, 0.0], yellow block: [0.000, 0.130, 0.0]}
