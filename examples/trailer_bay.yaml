# The paper's Fig. 6, with a planned path: Hilare 2 backs its trailer into a bay between two
# walls. The planner ends the route exactly on the goal, hitch straight (an exact shot to its
# goal tree, docs/planning.md). A box at the bay's mouth is on no map (world.obstacles): the
# short front laser (3 m) finds it after 3 s and the path ahead is deformed around it (one
# deformation); the laser on the trailer's rear looks into the bay as the trailer backs in
# (a robot backs only into space a sensor has observed).
#   build/pathdeform simulate examples/trailer_bay.yaml --out out/trailer_bay
# The yard, the bay and the box are made up for this example (no shared data).
name: trailer_bay
robot: {model: trailer, l_r: 0.65, l_t: 0.90}
obstacles:
  polygons:
    - [[-6, 0], [6, 0], [6, 0.2], [-6, 0.2]]              # the dock's wall
    - [[-1.0, -2.6], [-0.8, -2.6], [-0.8, 0], [-1.0, 0]]  # the bay's walls, 1.6 m apart
    - [[0.8, -2.6], [1.0, -2.6], [1.0, 0], [0.8, 0]]
    - [[-6, -8.2], [6, -8.2], [6, -8], [-6, -8]]          # the yard
    - [[-6.2, -8], [-6, -8], [-6, 0], [-6.2, 0]]
    - [[6, -8], [6.2, -8], [6.2, 0], [6, 0]]
world:
  obstacles:
    - [[0.5, -2.7], [0.75, -2.7], [0.75, -2.45], [0.5, -2.45]]   # the box nobody expected
path:
  start: [-3.0, -5.0, 0.0, 0.0]
  goal: [0.0, -2.45, -1.5707963267948966, 0.0]   # the trailer in the bay, the hitch straight
  planner: {iterations: 20000, time_limit: 20}
sensors:
  - {body: robot, pose: [0.4, 0.0, 0.0], fov: 4.71239, range: 3.0}
  - {body: trailer, pose: [-1.3, 0.0, 3.14159], fov: 3.14159, range: 6.0}
simulation: {dt: 0.02, timeout: 120.0, speed: 0.3}
