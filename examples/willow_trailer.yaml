# Willow Garage (planner seed 3: with seed 1 the planned path leads the trailer into an interval
# the deformation cannot clear, and the trailer replan finds nothing, issue 16):
# Willow Garage: Hilare 2 towing its trailer drives a path planned on the building's map from
# an east-west corridor into a north-south one (with one short reversing manoeuvre at the
# junction). Two pieces of furniture, staggered in the north-south corridor, that are not on the map (world.obstacles) stand on the
# path; only the laser finds them, and the path ahead is deformed around them on the fly.
#   build/pathdeform simulate examples/willow_trailer.yaml --out out/willow_trailer
# Map: maps/willow_garage/willow-full-0.05.pgm, ros-planning/navigation @1f335323 :
# navfn/maps/willow-full-0.05.pgm (BSD), a real laser-SLAM map of the Willow Garage building
# (see ../shared/data/README.md).
name: willow_trailer
map: ../../shared/data/maps/willow_garage/willow-full-0.05.yaml
robot:
  model: trailer
  l_r: 0.65
  l_t: 0.90
path:
  start: [35.0, 32.0, 3.14159, 0.0]    # heading west in the corridor y = 31.35 .. 32.65
  goal: [30.0, 25.5, -1.5708, 0.0]     # heading south in the corridor x = 29.2 .. 31.1
  # RRTConnect stops at its first path (about 0.6 s here); the limit only matters on a loaded machine.
  planner: {time_limit: 20.0, turning_radius: 1.5, reverse: true, seed: 3}
world:
  obstacles:
    - [[29.1, 27.6], [29.6, 27.6], [29.6, 28.0], [29.1, 28.0]]     # a chair against the west wall
    - [[30.6, 26.3], [31.1, 26.3], [31.1, 26.7], [30.6, 26.7]]     # a box against the east wall
sensor: {body: robot, pose: [0.4, 0.0, 0.0], fov: 3.14159, beams: 181, range: 6.0, noise: 0.01, rate: 10.0}
simulation: {dt: 0.02, timeout: 120.0, speed: 0.4}
deformation: {fourier_order: 4}
