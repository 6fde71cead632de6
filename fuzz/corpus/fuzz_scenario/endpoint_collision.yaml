robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 4.0}
obstacles:
  points: [[0.1, 0.0]]
deformation:
  max_iterations: 20
