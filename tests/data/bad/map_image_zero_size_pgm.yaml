# expect: zero-size image
robot: {model: unicycle}
map: ../maps/bad/zero_size_pgm.yaml
path: {start: [2, 2, 0], goal: [5, 2, 0]}
