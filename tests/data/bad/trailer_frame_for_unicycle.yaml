# expect: robot.bodies[0].frame: unknown frame
robot:
  model: unicycle
  bodies:
    - {frame: trailer, polygon: [[-0.4, -0.3], [0.4, -0.3], [0.4, 0.3], [-0.4, 0.3]]}
path:
  start: [0, 0, 0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}

