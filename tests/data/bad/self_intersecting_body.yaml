# expect: robot.bodies[0].polygon: not convex
robot:
  model: unicycle
  bodies: [{frame: robot, polygon: [[-0.4, -0.3], [0.4, 0.3], [0.4, -0.3], [-0.4, 0.5]]}]
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
