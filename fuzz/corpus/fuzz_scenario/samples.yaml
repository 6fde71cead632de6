robot:
  model: unicycle
path:
  samples:
    - [0.0, 0.0, 3.1]
    - [-0.1, 0.0, -3.1]
    - [-0.2, 0.0, 3.1]
  length: 0.2
