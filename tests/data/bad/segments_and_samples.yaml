# expect: path.samples: give either path.segments or path.samples
robot:
  model: trailer
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}
  samples: [[0, 0, 0, 0], [1, 0, 0, 0]]

