# A corridor fully blocked by a wall that is not on the map (world.obstacles): the path cannot
# be deformed around it, so the robot stops safely in front of it and the run ends as
# stopped_blocked (exit status 1), with no collision.
#   build/pathdeform simulate examples/corridor_blocked.yaml --out out/corridor_blocked
name: corridor_blocked
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 10.0}
obstacles:                      # the known map: corridor walls 2.4 m apart
  polygons:
    - [[-2.0, 1.2], [12.0, 1.2], [12.0, 1.4], [-2.0, 1.4]]
    - [[-2.0, -1.4], [12.0, -1.4], [12.0, -1.2], [-2.0, -1.2]]
    - [[-2.2, -1.4], [-2.0, -1.4], [-2.0, 1.4], [-2.2, 1.4]]  # both ends closed: no way round
    - [[12.0, -1.4], [12.2, -1.4], [12.2, 1.4], [12.0, 1.4]]
world:
  obstacles:
    - [[5.0, -1.3], [5.2, -1.3], [5.2, 1.3], [5.0, 1.3]]      # the unmapped wall, wall to wall
sensor: {body: robot, pose: [0.4, 0.0, 0.0], fov: 3.14159, beams: 181, range: 6.0, noise: 0.01, rate: 10.0}
simulation: {dt: 0.02, timeout: 60.0, speed: 0.5, blocked_timeout: 4.0}
