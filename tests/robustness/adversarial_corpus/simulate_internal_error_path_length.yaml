# Found by the adversarial generator (seed 20, case 0, reduced, then moved to the origin by
# hand): an obstacle point 0.29 m beside the robot with `clearance: 0.3`. `simulate` exits 3
# ("internal error: path: length must be positive and finite") before the first step;
# `deform` reports collision_free after 0 iterations with min clearance 0.288 m < clearance.
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 1.0], length: 0.63}
obstacles:
  points:
    - [0.26, 0.68]
deformation:
  clearance: 0.3
