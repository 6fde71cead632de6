# expect: path.start[2]: must be in [-1000, 1000] rad (got 1e+10)
robot: {model: unicycle}
path: {start: [0, 0, 1e10], segments: [{inputs: [1, 0], length: 2}]}
