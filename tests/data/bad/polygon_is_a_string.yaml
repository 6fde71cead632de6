# expect: robot.bodies[0].polygon: expected a sequence (got "box")
robot: {model: unicycle, bodies: [{frame: robot, polygon: box}]}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
