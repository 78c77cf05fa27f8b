suite: heldout_compose
description: >
  The paper's task perturbation for the pretrained base policy: the pretraining scene and
  layout, and compositions of pretrained words that pretraining never had together: a verb on
  an object it was never applied to (pick up the blue cube), a direction for an object never
  pushed that way (the red cube left, the green cube back, the blue cube right, the bowl left),
  a placement with another object (the green cube on the plate, the red cube in the bowl) and a
  relation with another target (the red cube near the blue cube). Every word is pretrained.
max_steps: 40
initial_states: 50
seed: 22
jitter: 0.02
yaw_jitter: 0.3
layout:            # x, y (m, table frame), yaw (rad): pretrain's
  red cube: [0.0, 0.0, 0]
  green cube: [0.0, 0.14, 0]
  blue cube: [0.0, -0.14, 0]
  plate: [0.17, 0.2, 0]
  bowl: [0.17, -0.2, 0]
  mug: [-0.15, 0.25, 0]
tasks:
  pick_blue:        {instruction: pick up the blue cube}
  push_red_left:    {instruction: push the red cube left}
  push_green_back:  {instruction: push the green cube back}
  push_blue_right:  {instruction: push the blue cube right}
  push_bowl_left:   {instruction: push the bowl left}
  green_on_plate:   {instruction: put the green cube on the plate, max_steps: 60}
  red_in_bowl:      {instruction: put the red cube in the bowl, max_steps: 60}
  red_near_blue:    {instruction: move the red cube near the blue cube, max_steps: 60}
