# expect: path.step: too coarse: a body moves up to 2 m in one cell of the path
# The README tutorial with path.step 2: its cells jumped over the box, and it was reported
# collision_free.
robot: {model: unicycle}
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}
  step: 2.0
obstacles:
  polygons: [[[3.8, -0.2], [4.2, -0.2], [4.2, 0.2], [3.8, 0.2]]]
