# Issue 20: the own Dubins curves (`reverse: false`) at `turning_radius: 1e-9`: the planner
# ignores its time limit.
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  goal: [4.0, 1.0, 0.5]
  planner: {time_limit: 1.0, turning_radius: 1.0e-9, reverse: false}
obstacles:
  polygons: [[[1.8, -0.1], [2.2, -0.1], [2.2, 0.4], [1.8, 0.4]]]
simulation: {timeout: 20.0}
