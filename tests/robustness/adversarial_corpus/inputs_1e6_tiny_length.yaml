# Issue 20: inputs [1e6, 0] over a length of 6e-6 of s: 6 m in one default step (0.04 > 6e-6),
# through the tutorial's box.
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1000000.0, 0.0], length: 6.0e-6}
obstacles:
  polygons: [[[2.8, -0.1], [3.2, -0.1], [3.2, 0.4], [2.8, 0.4]]]
