# Issue 20: `planner.turning_radius: 1e-9` (Reeds-Shepp): OMPL aborts (1e-9, exit 134) or the
# planner ignores its time limit and grows to a gigabyte (1e-7), in plan, deform and simulate.
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  goal: [4.0, 1.0, 0.5]
  planner: {time_limit: 1.0, turning_radius: 1e-9, reverse: true}
obstacles:
  polygons: [[[1.8, -0.1], [2.2, -0.1], [2.2, 0.4], [1.8, 0.4]]]
simulation: {timeout: 20.0}
