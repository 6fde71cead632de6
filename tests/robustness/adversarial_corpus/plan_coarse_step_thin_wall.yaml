# Issue 20: `plan` with a coarse step (2 m) across a 5 cm wall: samples on either side of the
# wall, the motion between them crosses it.
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  goal: [6.0, 0.0, 0.0]
  step: 2.0
  planner: {time_limit: 1.0, turning_radius: 0.8, seed: 3}
obstacles:
  polygons: [[[2.975, -2.5], [3.025, -2.5], [3.025, 2.5], [2.975, 2.5]]]
