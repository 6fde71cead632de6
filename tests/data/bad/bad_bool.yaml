# expect: deformation.decoupled_correction: expected true or false
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}
deformation:
  decoupled_correction: 3
