# expect: robot.l_r: unknown key for model car
robot:
  model: car
  l_r: 0.5
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}

