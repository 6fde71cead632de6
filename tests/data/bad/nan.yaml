# expect: path.start[2]: not a finite number
robot:
  model: trailer
path:
  start: [0.0, 0.0, .nan, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}

