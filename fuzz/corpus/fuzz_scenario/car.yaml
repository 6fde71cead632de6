name: f1tenth
robot:
  model: car
  wheelbase: 0.3302
  max_steering: 0.4189
  bodies:
    - {frame: robot, polygon: [[-0.125, 0.155], [0.455, 0.155], [0.455, -0.155], [-0.125, -0.155]]}
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 4.0}
  step: 0.02
obstacles:
  points: [[2.0, 0.05], [2.0, 0.1], [2.05, 0.1]]
deformation:
  bound_d0: 0.05
  bound_d1: 0.2
  time_budget: 5
  decoupled_correction: false
  tangential_gradient: keep
