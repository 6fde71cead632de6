# expect: obstacles.points[1][0]: must be in [-1e6, 1e6] m (got 1e+300)
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
obstacles: {points: [[1, 1], [1e300, 0]]}
