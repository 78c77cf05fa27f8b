# Made by `lfh-suite split` (tasks/split.hpp): change the split, not this file.
suite: blocks_final
scene: blocks
description: >
  Held-out goals that appear only in the final report: the goals of one novel object and six
  novel pairings.
max_steps: 40
initial_states: 50
seed: 35
jitter: 0.02
yaw_jitter: 0.3
tasks:
  pick_purple_block:  # novel object
    instruction: pick up the purple block
    layout: {bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple block: [0.000, 0.000, 0.0], purple cube: [0.000, 0.130, 0.0], red cube: [0.110, 0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  push_purple_block_left:  # novel object
    instruction: push the purple block left
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], purple block: [0.000, 0.130, 0.0], purple cube: [0.110, 0.065, 0.0], yellow block: [0.110, -0.065, 0.0]}
  push_purple_block_right:  # novel object
    instruction: push the purple block right
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], purple block: [0.000, -0.130, 0.0], purple cube: [0.000, 0.000, 0.0], red block: [0.000, 0.130, 0.0]}
  push_purple_block_forward:  # novel object
    instruction: push the purple block forward
    layout: {bowl: [0.200, -0.220, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], purple block: [0.000, -0.130, 0.0], purple cube: [0.000, 0.000, 0.0], red block: [0.110, 0.065, 0.0]}
  push_purple_block_back:  # novel object
    instruction: push the purple block back
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], purple block: [0.110, 0.065, 0.0], yellow block: [0.000, 0.130, 0.0]}
  purple_block_on_plate:  # novel object
    instruction: put the purple block on the plate
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple block: [0.000, 0.000, 0.0], purple cube: [0.110, -0.065, 0.0], red cube: [0.000, -0.130, 0.0]}
  purple_block_in_bowl:  # novel object
    instruction: put the purple block in the bowl
    max_steps: 60
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple block: [0.000, -0.130, 0.0], red cube: [0.110, 0.065, 0.0], yellow block: [0.000, 0.000, 0.0]}
  purple_block_near_red_block:  # novel object
    instruction: move the purple block near the red block
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], purple block: [0.110, 0.065, 0.0], purple cube: [0.000, 0.000, 0.0], red block: [0.110, -0.065, 0.0]}
  push_green_block_right:  # novel pairing
    instruction: push the green block right
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red block: [0.110, -0.065, 0.0], red cube: [0.110, 0.065, 0.0]}
  push_purple_cube_forward:  # novel pairing
    instruction: push the purple cube forward
    layout: {blue cube: [0.000, 0.130, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, 0.065, 0.0], red cube: [0.110, -0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  pick_green_block:  # novel pairing
    instruction: pick up the green block
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, 0.000, 0.0], red cube: [0.000, -0.130, 0.0]}
  blue_cube_on_plate:  # novel pairing
    instruction: put the blue cube on the plate
    max_steps: 60
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.110, 0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  yellow_block_in_bowl:  # novel pairing
    instruction: put the yellow block in the bowl
    max_steps: 60
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, -0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  yellow_block_near_green_block:  # novel pairing
    instruction: move the yellow block near the green block
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red block: [0.000, 0.000, 0.0], yellow block: [0.110, 0.065, 0.0]}
