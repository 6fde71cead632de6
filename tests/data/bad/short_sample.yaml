# expect: path.samples[1]: expected 4 numbers
robot:
  model: trailer
path:
  samples: [[0, 0, 0, 0], [1, 0, 0]]

