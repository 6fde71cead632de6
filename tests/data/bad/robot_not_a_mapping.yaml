# expect: robot: expected a mapping (got "unicycle")
robot: unicycle
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
