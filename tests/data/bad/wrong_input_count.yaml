# expect: path.segments[0].inputs: expected 2 numbers
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0, 0.0], length: 8.0}

