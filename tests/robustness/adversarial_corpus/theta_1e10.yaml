# Issue 20: a start angle of 1e10 rad passes the reader and fails later under another name.
robot:
  model: trailer
path:
  start: [0.0, 0.0, 1.0e10, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 5.0}
obstacles:
  points: [[2.5, 0.6]]
simulation: {timeout: 30.0}
