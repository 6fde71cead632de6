# expect: path.step: at least 0.001 for a planned path (got 1e-09)
robot: {model: unicycle}
path: {start: [0, 0, 0], goal: [5, 0, 0], step: 1e-9}
