# Intel Research Lab (Seattle): a TurtleBot3 Waffle (a unicycle) drives a path planned on the
# lab's map (note the map's rotated origin) from the north corridor into the west corridor;
# two boxes that are not on the map (world.obstacles) stand on the path.
#   build/pathdeform simulate examples/intel_unicycle.yaml --out out/intel_unicycle
# Map: maps/intel_lab_benchmr/intel-lab.png, robot-motion/bench-mr @c10ef1c8 :
# bin/image_mazes/intel-lab.png (MIT; the underlying Intel Research Lab data has no explicit
# licence), with the derived intel-lab.aligned.yaml (origin yaw 0.048 rad) (see
# ../shared/data/README.md).
name: intel_unicycle
map: ../../shared/data/maps/intel_lab_benchmr/intel-lab.aligned.yaml
robot:
  model: unicycle
  bodies:                 # TurtleBot3 Waffle footprint (../shared/data/robots/robot_params.yaml)
    - {frame: robot, polygon: [[-0.205, -0.155], [0.077, -0.155], [0.077, 0.155], [-0.205, 0.155]]}
path:
  start: [0.0, 0.0, 3.14159]
  goal: [-6.6, -8.0, -1.5708]
  planner: {time_limit: 3.0, turning_radius: 0.4, reverse: true, seed: 2}
world:
  obstacles:
    - [[-1.8, -0.05], [-1.45, -0.05], [-1.45, 0.3], [-1.8, 0.3]]     # a box in the north corridor
    - [[-6.2, -5.3], [-5.85, -5.3], [-5.85, -4.95], [-6.2, -4.95]]   # a box in the west corridor
sensor: {body: robot, pose: [0.0, 0.0, 0.0], fov: 6.28319, beams: 360, range: 3.5, noise: 0.01, rate: 5.0}
simulation: {dt: 0.02, timeout: 200.0, speed: 0.26}
