# expect: path.segments[0].inputs[0]: must be in [-1000, 1000] (got 1e+06)
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1e6, 0], length: 1e-6}]}
