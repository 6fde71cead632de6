name: corridor
robot:
  model: trailer
  l_r: 0.65
  l_t: 0.90
  max_hitch_angle: 1.2217
  bodies:
    - {frame: robot,   polygon: [[-0.4, -0.3], [0.4, -0.3], [0.4, 0.3], [-0.4, 0.3]]}
    - {frame: trailer, polygon: [[-1.3, -0.35], [-0.2, -0.35], [-0.2, 0.35], [-1.3, 0.35]]}
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}
  step: 0.04
obstacles:
  points: [[4.0, 0.15]]
  polygons: [[[3.8, 0.2], [4.2, 0.2], [4.2, 0.6], [3.8, 0.6]]]
  spacing: 0.05
deformation:
  fourier_order: 3
  d0: 0.1
  d1: 0.6
  eta_max: 0.03
  alpha: 1.0
  clearance: 0.05
  max_iterations: 500
  time_budget: 10.0
  stall_iterations: 100
  direction: optimal
  inside: penetration
  decoupled_correction: true
  rank_tolerance: 1e-10
  bound_d0: 0.05
  bound_d1: 0.25
