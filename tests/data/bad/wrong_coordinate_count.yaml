# expect: path.start: expected 4 numbers for model trailer (got 3)
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}

