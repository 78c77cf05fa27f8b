suite: drawer
description: >
  The articulated fixture: the drawer starts half open (6 cm), to be opened (at least 8 cm) or
  closed (at most 2 cm); the objects stay where the training suite has them.
max_steps: 40
initial_states: 20
seed: 23
jitter: 0.02
yaw_jitter: 0.3
layout:            # x, y (m, table frame), yaw (rad)
  red cube: [0.0, 0.0, 0]
  green cube: [0.0, 0.14, 0]
  blue cube: [0.0, -0.14, 0]
  plate: [0.17, 0.2, 0]
  bowl: [0.17, -0.2, 0]
  mug: [-0.15, 0.25, 0]
fixtures:
  drawer: 0.06
tasks:
  open_drawer:  {instruction: open the drawer}
  close_drawer: {instruction: close the drawer}
