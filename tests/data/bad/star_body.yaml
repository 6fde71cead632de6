# expect: robot.bodies[0].polygon: not convex
robot:
  model: unicycle
  bodies: [{frame: robot, polygon: [[0, 1], [-0.95, 0.31], [0.59, -0.81], [0.59, 0.81], [-0.95, -0.31]]}]
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
