# expect: robot.bodies[1].polygon: needs at least 3 vertices
robot:
  model: trailer
  bodies:
    - {frame: robot, polygon: [[-0.4, -0.3], [0.4, -0.3], [0.4, 0.3], [-0.4, 0.3]]}
    - {frame: trailer, polygon: [[-1.3, -0.35], [-0.2, -0.35]]}
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}

