# expect: world.obstacles[0]: not a simple polygon
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
world: {obstacles: [[[3, 3], [5, 4], [5, 3], [3, 5]]]}
