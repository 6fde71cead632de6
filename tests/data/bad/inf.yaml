# expect: obstacles.points[1][0]: not a finite number
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}
obstacles:
  points: [[1.0, 2.0], [.inf, 0.0]]
