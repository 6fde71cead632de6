# expect: robot.model: duplicate key
robot:
  model: trailer
  model: car
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}

