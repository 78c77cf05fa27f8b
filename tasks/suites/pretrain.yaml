suite: pretrain
description: >
  The base policy's multi-task behaviour cloning, the analogue of a VLA's pretraining: every
  object, every direction, every verb and relation of the grammar appears in some task, in the
  training scene over 100 jittered layouts per task. heldout_compose holds the compositions of
  these words that are never trained (tests/tasks/test_suites.cpp checks both halves of that).
  Left out for the expert's sake: the bowl's forward push (it meets the cabinet now and then and
  is launched off the table: 21 of 30) and the green cube's left push (28 of 30 here, its misses
  a few mm short), whose words the other tasks carry.
max_steps: 40
initial_states: 100
seed: 21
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
  pick_red:         {instruction: pick up the red cube}
  pick_green:       {instruction: pick up the green cube}
  push_red_fwd:     {instruction: push the red cube forward}
  push_red_right:   {instruction: push the red cube right}
  push_red_back:    {instruction: push the red cube back}
  push_green_fwd:   {instruction: push the green cube forward}
  push_green_right: {instruction: push the green cube right}
  push_blue_fwd:    {instruction: push the blue cube forward}
  push_blue_left:   {instruction: push the blue cube left}
  push_blue_back:   {instruction: push the blue cube back}
  push_bowl_right:  {instruction: push the bowl right}
  red_on_plate:     {instruction: put the red cube on the plate, max_steps: 60}
  blue_on_plate:    {instruction: put the blue cube on the plate, max_steps: 60}
  green_in_bowl:    {instruction: put the green cube in the bowl, max_steps: 60}
  blue_in_bowl:     {instruction: put the blue cube in the bowl, max_steps: 60}
  red_near_green:   {instruction: move the red cube near the green cube, max_steps: 60}
