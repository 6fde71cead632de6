# expect: path.segments[1].length: must be positive (got -2)
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 4.0}
    - {inputs: [1.0, 0.0], length: -2}

