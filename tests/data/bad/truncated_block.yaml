# expect: path.segments: expected a sequence (got null)
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
