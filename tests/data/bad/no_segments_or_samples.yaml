# expect: path.segments: missing required key
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]

