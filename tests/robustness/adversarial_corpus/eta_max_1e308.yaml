# Issue 20: `eta_max: 1e308`: the robot crabs sideways and theta reaches 98 rad, exit 0.
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 6.0}
obstacles:
  polygons: [[[2.8, -0.1], [3.2, -0.1], [3.2, 0.4], [2.8, 0.4]]]
deformation:
  eta_max: 1.0e308
