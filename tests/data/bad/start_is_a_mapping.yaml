# expect: path.start: expected a sequence of 3 numbers for model unicycle (got a mapping)
robot: {model: unicycle}
path: {start: {x: 0, y: 0}, segments: [{inputs: [1, 0], length: 2}]}
