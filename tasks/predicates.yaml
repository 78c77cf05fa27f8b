# Every threshold of the task grammar's predicates (metres; fixture positions in the joint's unit).
lifted_height: 0.05       # Lifted(x): x's centre at least this far above where it started
near_distance: 0.10       # Near(x, y): horizontal distance between centres at most this
pushed_distance: 0.05     # Pushed(x, dir): moved at least this far along dir
table_tolerance: 0.02     # Near / Pushed: height change that still means "on the table"
open_position: 0.08       # Open(drawer): drawer slid out at least this far
closed_position: 0.02     # Closed(drawer): at most this far out

# On(x, y) / In(x, y): x released, its centre within `radius` of y's centre horizontally and
# between 0 and `max_height` above y's origin.
on:
  plate: {radius: 0.06, max_height: 0.05}
  bowl: {radius: 0.065, max_height: 0.06}
in:
  bowl: {radius: 0.06, max_height: 0.05}
