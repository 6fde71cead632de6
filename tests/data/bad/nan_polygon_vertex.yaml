# expect: obstacles.polygons[0][2][1]: not a finite number (got .nan)
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
obstacles: {polygons: [[[1, 1], [2, 1], [2, .nan]]]}
