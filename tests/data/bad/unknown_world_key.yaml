# expect: world.polygons: unknown key
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
world: {polygons: [[[1, 1], [2, 1], [2, 2]]]}
