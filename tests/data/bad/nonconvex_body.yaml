# expect: robot.bodies[0].polygon: not convex
robot:
  model: trailer
  bodies:
    - {frame: robot, polygon: [[0, 0], [1, 0], [0.2, 0.2], [0, 1]]}
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}

