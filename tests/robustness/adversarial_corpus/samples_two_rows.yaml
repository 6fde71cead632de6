# Issue 20: a `samples` path of two rows through the tutorial's box: one cell, 6 m long.
robot:
  model: unicycle
path:
  samples:
    - [0.0, 0.0, 0.0]
    - [6.0, 0.0, 0.0]
obstacles:
  polygons: [[[2.8, -0.1], [3.2, -0.1], [3.2, 0.4], [2.8, 0.4]]]
