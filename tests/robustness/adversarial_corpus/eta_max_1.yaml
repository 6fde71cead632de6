# Issue 20: `eta_max: 1` on the tutorial: the linearisation breaks and the result cannot be
# driven (max |u_perp| 0.115 reported with `collision_free`).
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 6.0}
obstacles:
  polygons: [[[2.8, -0.1], [3.2, -0.1], [3.2, 0.4], [2.8, 0.4]]]
deformation:
  eta_max: 1.0
