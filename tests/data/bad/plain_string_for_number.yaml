# expect: deformation.alpha: expected a number (got "abc")
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}
deformation:
  alpha: abc
