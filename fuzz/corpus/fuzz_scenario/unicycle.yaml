robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.1], length: 3.0}
    - {inputs: [1.0, 0.0], length: 3.0}
obstacles:
  polygons: [[[3.0, 0.3], [3.4, 0.3], [3.4, 0.7], [3.0, 0.7]]]
deformation:
  fourier_order: 3
  inside: zero
  direction: simple
