# Issue 20: the README tutorial with path.step: 2.0. Consecutive footprints are 2 m apart;
# the path drives through the box between two samples (it must not be `collision_free`).
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 6.0}
  step: 2.0
obstacles:
  polygons: [[[2.8, -0.1], [3.2, -0.1], [3.2, 0.4], [2.8, 0.4]]]
