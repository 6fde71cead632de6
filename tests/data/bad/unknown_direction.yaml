# expect: deformation.direction: unknown direction
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}
deformation:
  direction: fastest
