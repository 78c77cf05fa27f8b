suite: heldout_push_wide
description: >
  heldout_push widened to every new push the scripted expert can make: the training scene and
  layout, each cube pushed in each direction SFT never pushed it (SFT pushed only the red cube
  forward and the green cube left), and the bowl, a distractor in SFT, pushed forward, left or
  right (the expert cannot push the bowl back, the flat plate or the mug reliably). 52 % of the
  relabels in heldout_push's LfH runs name one of these goals, against 25 % one of its own
  (docs/RESULTS.md): the pushes a failed attempt makes by accident are goals of this suite.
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
  push_green_right: {instruction: push the green cube right}
  push_green_back:  {instruction: push the green cube back}
  push_blue_fwd:    {instruction: push the blue cube forward}
  push_blue_left:   {instruction: push the blue cube left}
  push_blue_right:  {instruction: push the blue cube right}
  push_blue_back:   {instruction: push the blue cube back}
  push_bowl_fwd:    {instruction: push the bowl forward}
  push_bowl_left:   {instruction: push the bowl left}
  push_bowl_right:  {instruction: push the bowl right}
