suite: cold_start
description: >
  A deliberately easy cold start for the learning test. The fingers start closed, low, just
  behind the red cube, so an untrained policy's exploration sometimes shoves it a few cm; the
  commanded goal (the red cube on the plate) is out of its reach (in 20 steps even the
  scripted expert cannot place it: the suite is not in the experts' sweep), so every group is all-zero
  and GRPO's gradient is exactly zero. Hindsight can still name the shoves ("push the red cube
  forward", ...), and a policy trained on those labels can then be commanded them.
max_steps: 20
initial_states: 8
seed: 21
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
  red_on_plate: {instruction: put the red cube on the plate}
