robot:
  model: unicycle
path:
  samples:
    - [0.0, 0.0, 3.1]
    - [-1.0, 0.01, -3.1]
    - [-2.0, 0.02, 3.1]
  length: 2.0
