# expect: truncated
robot: {model: unicycle}
map: ../maps/bad/truncated_png.yaml
path: {start: [2, 2, 0], goal: [5, 2, 0]}
