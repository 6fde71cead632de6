# Nav2 depot: a TurtleBot3 Waffle (a unicycle) drives a path planned on the depot's map
# between the shelves; three boxes that are not on the map (world.obstacles) stand on it.
#   build/pathdeform simulate examples/depot_unicycle.yaml --out out/depot_unicycle
# Map: maps/nav2_depot/depot.{pgm,yaml}, ros-navigation/navigation2 @a3a97043 :
# nav2_bringup/maps/depot.{pgm,yaml} (Apache-2.0), the map of a simulated depot world
# (see ../shared/data/README.md).
name: depot_unicycle
map: ../../shared/data/maps/nav2_depot/depot.yaml
robot:
  model: unicycle
  bodies:                 # TurtleBot3 Waffle footprint (../shared/data/robots/robot_params.yaml)
    - {frame: robot, polygon: [[-0.205, -0.155], [0.077, -0.155], [0.077, 0.155], [-0.205, 0.155]]}
path:
  start: [2.0, 2.0, 0.0]
  goal: [27.0, 9.0, 1.5708]
  planner: {time_limit: 3.0, turning_radius: 0.4, reverse: true, seed: 3}
world:
  obstacles:                                                        # boxes left in the aisles
    - [[6.2, 4.3], [6.55, 4.3], [6.55, 4.65], [6.2, 4.65]]
    - [[10.6, 6.65], [10.9, 6.65], [10.9, 6.95], [10.6, 6.95]]
    - [[18.3, 8.3], [18.65, 8.3], [18.65, 8.65], [18.3, 8.65]]
sensor: {body: robot, pose: [0.0, 0.0, 0.0], fov: 6.28319, beams: 360, range: 3.5, noise: 0.01, rate: 5.0}
simulation: {dt: 0.02, timeout: 200.0, speed: 0.26}
