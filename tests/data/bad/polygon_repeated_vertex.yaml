# expect: obstacles.polygons[0]: vertex 2 repeats vertex 1
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
obstacles: {polygons: [[[0, 2], [1, 2], [1, 2], [1, 3], [0, 3]]]}
