# expect: truncated pixel data
robot: {model: unicycle}
map: ../maps/bad/truncated_pgm.yaml
path: {start: [2, 2, 0], goal: [5, 2, 0]}
