# Issue 20: a closing (repeated) polygon vertex is reported as "edges 0 and 2 cross".
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 6.0}
obstacles:
  polygons: [[[2.8, -0.1], [3.2, -0.1], [3.2, 0.4], [2.8, 0.4], [2.8, -0.1]]]
