scene: tabletop
description: >
  The kitchen table of every suite before the blocks world: three cubes, a plate, a bowl, a mug
  and a drawer, every object on the table in every episode.
model: tabletop.xml
objects:            # name: footprint radius on the table (m), in the privileged state's order
  red cube: 0.029
  green cube: 0.029
  blue cube: 0.029
  bowl: 0.081
  plate: 0.075
  mug: 0.045
fixtures: [drawer]
