# expect: path.segments: expected a sequence
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments: {inputs: [1.0, 0.0], length: 8.0}

