suite: heldout_push
description: >
  Task perturbation aimed at what hindsight can name: the training scene and layout, and six
  pushes SFT never saw, in a direction it never pushed that object (SFT pushed only the red cube
  forward and the green cube left) or of a cube it only had as a distractor. The
  SFT policy's failed attempts push cubes in the wrong direction now and then, and those
  achievements are themselves goals of this suite, as the relabels of LIBERO's suites often are.
max_steps: 40
initial_states: 50
seed: 14
jitter: 0.02
yaw_jitter: 0.3
layout:            # x, y (m, table frame), yaw (rad): the training suite's
  red cube: [0.0, 0.0, 0]
  green cube: [0.0, 0.14, 0]
  blue cube: [0.0, -0.14, 0]
  plate: [0.17, 0.2, 0]
  bowl: [0.17, -0.2, 0]
  mug: [-0.15, 0.25, 0]
tasks:
  push_red_left:    {instruction: push the red cube left}
  push_red_right:   {instruction: push the red cube right}
  push_red_back:    {instruction: push the red cube back}
  push_green_fwd:   {instruction: push the green cube forward}
  push_green_back:  {instruction: push the green cube back}
  push_blue_fwd:    {instruction: push the blue cube forward}
