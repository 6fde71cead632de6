# expect: robot.max_hitch_angle: must be in (0, pi)
robot:
  model: trailer
  max_hitch_angle: 3.5
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}

