# expect: obstacle: unknown key
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}
obstacle:
  points: [[1, 2]]
