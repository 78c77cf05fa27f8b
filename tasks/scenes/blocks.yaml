scene: blocks
description: >
  The world where language can generalise (docs/RESULTS.md): five colours x two shapes of small
  object (a 4 cm cube; a block, 3.2 cm wide and 6 cm tall), a plate and a bowl, so the grammar
  composes 160 goals from 18 content words. A suite's task names which objects are on the table
  (its layout); the others wait on shelves beside the table, out of view. No fixtures.
model: blocks.xml
objects:            # name: footprint radius on the table (m), in the privileged state's order
  red cube: 0.029
  red block: 0.023
  green cube: 0.029
  green block: 0.023
  blue cube: 0.029
  blue block: 0.023
  yellow cube: 0.029
  yellow block: 0.023
  purple cube: 0.029
  purple block: 0.023
  plate: 0.075
  bowl: 0.081
fixtures: []
