# MIT Stata Center basement: an F1TENTH-scale car-like robot drives a Reeds-Shepp path planned
# on the map (turning radius 0.8 m) from the long south corridor into the west corridor. Two
# boxes that are not on the map (world.obstacles) stand on the path; the laser finds them.
#   build/pathdeform simulate examples/stata_car.yaml --out out/stata_car
# Map: maps/f1tenth_stata_basement/stata_basement.png, f1tenth/f1tenth_gym @4fdb9c7e :
# gym/f110_gym/envs/maps/stata_basement.{png,yaml} (MIT), a real map of the MIT Stata Center
# basement (see ../shared/data/README.md).
name: stata_car
map: ../../shared/data/maps/f1tenth_stata_basement/stata_basement.yaml
robot:
  model: car
  wheelbase: 0.3302       # F1TENTH
  max_steering: 0.4189
  bodies:                 # 0.58 x 0.31 m about the rear axle
    - {frame: robot, polygon: [[-0.125, -0.155], [0.455, -0.155], [0.455, 0.155], [-0.125, 0.155]]}
path:
  start: [-6.0, -0.4, 3.14159, 0.0]    # heading west in the south corridor (y = -2.0 .. 1.2)
  goal: [-20.3, 10.0, 1.5708, 0.0]     # heading north in the west corridor (x = -22.4 .. -18.2)
  planner: {time_limit: 3.0, turning_radius: 0.8, reverse: true, seed: 5}
world:
  obstacles:
    - [[-11.4, -0.1], [-11.0, -0.1], [-11.0, 0.3], [-11.4, 0.3]]       # a box in the south corridor
    - [[-19.5, 6.2], [-19.1, 6.2], [-19.1, 6.6], [-19.5, 6.6]]         # a box in the west corridor
sensor: {body: robot, pose: [0.3, 0.0, 0.0], fov: 4.71239, beams: 271, range: 8.0, noise: 0.01, rate: 10.0}
simulation: {dt: 0.02, timeout: 120.0, speed: 0.5}
