suite: close_start
description: >
  RL from scratch, from the cold_start suite's pose (fingers closed, low, just behind the red
  cube). Four goals on the red cube: pushes forward, left and right, and the cube on the plate
  (out of an untrained policy's reach). Exploration shoves the cube now and then, mostly
  forward, so a group commanded one goal often achieves another: the setting where hindsight
  turns failed groups into signal for the suite's own tasks.
max_steps: 20          # per task below: what the scripted experts need
initial_states: 8
seed: 22
jitter: 0.003
yaw_jitter: 0.1
gripper: [-0.03, 0.0, 0.022]
gripper_closed: true
layout:            # x, y (m, table frame), yaw (rad)
  red cube: [0.0, 0.0, 0]
  green cube: [0.0, 0.22, 0]
  blue cube: [0.0, -0.22, 0]
  plate: [0.2, 0.25, 0]
  bowl: [0.2, -0.25, 0]
  mug: [-0.2, 0.3, 0]
tasks:
  push_red_fwd:   {instruction: push the red cube forward}
  push_red_left:  {instruction: push the red cube left, max_steps: 30}   # the experts need the time
  push_red_right: {instruction: push the red cube right, max_steps: 30}  # to go round the cube
  red_on_plate:   {instruction: put the red cube on the plate, max_steps: 45}
