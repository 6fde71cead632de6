# The rostest's scenario: the Nav2 depot map (known, published on /map), a TurtleBot3 Waffle
# planned 4 m along the first aisle, a box that is not on the map beside the path.
# Map: ../shared/data/maps/nav2_depot/depot.{pgm,yaml}, ros-navigation/navigation2 @a3a97043
# (Apache-2.0; see ../shared/data/README.md).
name: depot_short
map: ../../../shared/data/maps/nav2_depot/depot.yaml
robot:
  model: unicycle
  bodies:
    - {frame: robot, polygon: [[-0.205, -0.155], [0.077, -0.155], [0.077, 0.155], [-0.205, 0.155]]}
path:
  start: [2.0, 2.0, 0.0]
  goal: [6.0, 2.0, 0.0]
  planner: {time_limit: 3.0, turning_radius: 0.4, reverse: true, seed: 3}
world:
  obstacles:
    - [[4.0, 1.75], [4.3, 1.75], [4.3, 2.05], [4.0, 2.05]]
sensor: {body: robot, pose: [0.0, 0.0, 0.0], fov: 6.28319, beams: 360, range: 3.5, noise: 0.01, rate: 5.0}
simulation: {dt: 0.02, timeout: 300.0, speed: 0.26}
