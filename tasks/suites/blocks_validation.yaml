# Made by `lfh-suite split` (tasks/split.hpp): change the split, not this file.
suite: blocks_validation
scene: blocks
description: >
  Held-out goals where every method, variant and setting is chosen: the goals of one novel
  object and six novel pairings.
max_steps: 40
initial_states: 50
seed: 33
jitter: 0.02
yaw_jitter: 0.3
tasks:
  pick_blue_block:  # novel object
    instruction: pick up the blue block
    layout: {blue block: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.000, 0.0], red block: [0.000, 0.130, 0.0]}
  push_blue_block_left:  # novel object
    instruction: push the blue block left
    layout: {blue block: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], green cube: [0.000, -0.130, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.000, 0.000, 0.0]}
  push_blue_block_right:  # novel object
    instruction: push the blue block right
    layout: {blue block: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, -0.130, 0.0], red cube: [0.000, 0.000, 0.0]}
  push_blue_block_forward:  # novel object
    instruction: push the blue block forward
    layout: {blue block: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, -0.130, 0.0], red block: [0.110, -0.065, 0.0], yellow block: [0.110, 0.065, 0.0]}
  push_blue_block_back:  # novel object
    instruction: push the blue block back
    layout: {blue block: [0.000, 0.130, 0.0], blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, -0.130, 0.0]}
  blue_block_on_plate:  # novel object
    instruction: put the blue block on the plate
    max_steps: 60
    layout: {blue block: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, -0.130, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], yellow block: [0.110, -0.065, 0.0]}
  blue_block_in_bowl:  # novel object
    instruction: put the blue block in the bowl
    max_steps: 60
    layout: {blue block: [0.000, 0.000, 0.0], blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], yellow block: [0.000, 0.130, 0.0]}
  blue_block_near_yellow_block:  # novel object
    instruction: move the blue block near the yellow block
    max_steps: 60
    layout: {blue block: [0.000, 0.000, 0.0], blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, 0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  push_red_block_right:  # novel pairing
    instruction: push the red block right
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], green cube: [0.000, -0.130, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, 0.065, 0.0], yellow block: [0.000, 0.130, 0.0]}
  push_blue_cube_forward:  # novel pairing
    instruction: push the blue cube forward
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, 0.065, 0.0], red cube: [0.000, 0.130, 0.0]}
  pick_red_block:  # novel pairing
    instruction: pick up the red block
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, 0.065, 0.0], yellow block: [0.000, 0.130, 0.0]}
  green_cube_on_plate:  # novel pairing
    instruction: put the green cube on the plate
    max_steps: 60
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], yellow block: [0.110, -0.065, 0.0]}
  red_cube_in_bowl:  # novel pairing
    instruction: put the red cube in the bowl
    max_steps: 60
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, -0.130, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.000, 0.130, 0.0]}
  red_cube_near_green_block:  # novel pairing
    instruction: move the red cube near the green block
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.000, 0.130, 0.0], yellow block: [0.000, -0.130, 0.0]}
