# expect: path.step: too many samples
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 1e300}]}
