suite: retain
description: >
  Retention: six pretrained compositions (tasks of pretrain.yaml) evaluated beside every held-out
  result, so that a method that learns the held-out goals by erasing what the base policy could
  do shows it. Chosen to share words with heldout_compose_hard's goals (the verb and object, or
  the verb and direction or relation: where an update on a held-out goal reaches), one or more
  per verb; posed in pretrain's scene, from initial states of their own (another seed).
max_steps: 40
initial_states: 50
seed: 23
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
  pick_green:       {instruction: pick up the green cube}
  push_blue_fwd:    {instruction: push the blue cube forward}
  push_green_right: {instruction: push the green cube right}
  push_bowl_right:  {instruction: push the bowl right}
  red_on_plate:     {instruction: put the red cube on the plate, max_steps: 60}
  blue_in_bowl:     {instruction: put the blue cube in the bowl, max_steps: 60}
