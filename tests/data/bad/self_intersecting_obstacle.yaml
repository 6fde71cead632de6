# expect: obstacles.polygons[0]: not a simple polygon
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}
obstacles:
  polygons: [[[0, 0], [2, 2], [2, 0], [0, 1]]]
