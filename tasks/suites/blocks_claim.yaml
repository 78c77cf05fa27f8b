# Made by `lfh-suite split` (tasks/split.hpp): change the split, not this file.
suite: blocks_claim
scene: blocks
description: >
  The registered claim's held-out goals (docs/RESULTS.md): the goals of one novel object and
  six novel pairings; run once with the claim protocol, never used to choose anything.
max_steps: 40
initial_states: 50
seed: 34
jitter: 0.02
yaw_jitter: 0.3
tasks:
  pick_yellow_cube:  # novel object
    instruction: pick up the yellow cube
    layout: {blue cube: [0.000, 0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.110, -0.065, 0.0], yellow cube: [0.000, -0.130, 0.0]}
  push_yellow_cube_left:  # novel object
    instruction: push the yellow cube left
    layout: {blue cube: [0.110, 0.065, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, 0.000, 0.0], yellow block: [0.110, -0.065, 0.0], yellow cube: [0.000, -0.130, 0.0]}
  push_yellow_cube_right:  # novel object
    instruction: push the yellow cube right
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], yellow block: [0.000, 0.130, 0.0], yellow cube: [0.000, -0.130, 0.0]}
  push_yellow_cube_forward:  # novel object
    instruction: push the yellow cube forward
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.110, 0.065, 0.0], yellow cube: [0.000, -0.130, 0.0]}
  push_yellow_cube_back:  # novel object
    instruction: push the yellow cube back
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], yellow cube: [0.000, 0.130, 0.0]}
  yellow_cube_on_plate:  # novel object
    instruction: put the yellow cube on the plate
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.000, 0.0], red block: [0.110, 0.065, 0.0], yellow block: [0.000, -0.130, 0.0], yellow cube: [0.110, -0.065, 0.0]}
  yellow_cube_in_bowl:  # novel object
    instruction: put the yellow cube in the bowl
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green cube: [0.000, 0.000, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.000, -0.130, 0.0], yellow block: [0.110, -0.065, 0.0], yellow cube: [0.110, 0.065, 0.0]}
  yellow_cube_near_yellow_block:  # novel object
    instruction: move the yellow cube near the yellow block
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red cube: [0.110, -0.065, 0.0], yellow block: [0.000, -0.130, 0.0], yellow cube: [0.000, 0.000, 0.0]}
  push_yellow_block_back:  # novel pairing
    instruction: push the yellow block back
    layout: {blue cube: [0.000, 0.000, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.000, 0.130, 0.0], red cube: [0.110, -0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  push_red_cube_left:  # novel pairing
    instruction: push the red cube left
    layout: {blue cube: [0.110, -0.065, 0.0], bowl: [0.200, -0.220, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, 0.000, 0.0], red cube: [0.110, 0.065, 0.0], yellow block: [0.000, -0.130, 0.0]}
  pick_green_cube:  # novel pairing
    instruction: pick up the green cube
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, -0.130, 0.0], green cube: [0.110, -0.065, 0.0], plate: [0.200, 0.220, 0.0], red cube: [0.000, 0.000, 0.0], yellow block: [0.000, 0.130, 0.0]}
  green_block_on_plate:  # novel pairing
    instruction: put the green block on the plate
    max_steps: 60
    layout: {blue cube: [0.000, -0.130, 0.0], bowl: [0.200, -0.220, 0.0], green block: [0.110, -0.065, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], red block: [0.000, 0.000, 0.0]}
  green_cube_in_bowl:  # novel pairing
    instruction: put the green cube in the bowl
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green block: [0.000, 0.000, 0.0], green cube: [0.110, 0.065, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, -0.065, 0.0], red block: [0.000, -0.130, 0.0]}
  green_cube_near_red_block:  # novel pairing
    instruction: move the green cube near the red block
    max_steps: 60
    layout: {bowl: [0.200, -0.220, 0.0], green cube: [0.000, 0.130, 0.0], plate: [0.200, 0.220, 0.0], purple cube: [0.110, 0.065, 0.0], red block: [0.000, 0.000, 0.0], yellow block: [0.110, -0.065, 0.0]}
