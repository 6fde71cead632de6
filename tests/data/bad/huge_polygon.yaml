# expect: obstacles.spacing: too many boundary samples
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
obstacles: {polygons: [[[0, 5], [1e6, 5], [1e6, 6]]]}
