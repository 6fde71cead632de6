# expect: deformation.fourier_order: expected an integer (got 2.5)
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}
deformation:
  fourier_order: 2.5
