# The start configuration lies inside an obstacle: the run must end endpoint_in_collision
# (exit code 1, result.json written).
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
