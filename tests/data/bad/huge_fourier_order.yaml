# expect: deformation.fourier_order: at most 50
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}
deformation:
  fourier_order: 51
