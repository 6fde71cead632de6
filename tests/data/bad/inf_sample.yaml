# expect: path.samples[1][0]: not a finite number (got .inf)
robot: {model: unicycle}
path: {samples: [[0, 0, 0], [.inf, 0, 0]], length: 1}
