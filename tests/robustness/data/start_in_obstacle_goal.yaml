# The start lies inside an obstacle polygon and a goal is given: plan reports start_invalid,
# deform and simulate (which plan first) end with it too; exit 1, nothing claims success.
robot: {model: unicycle}
path: {start: [0.0, 0.0, 0.0], goal: [5.0, 0.0, 0.0], planner: {time_limit: 2.0, seed: 1}}
obstacles:
  polygons: [[[-0.3, -0.3], [0.3, -0.3], [0.3, 0.3], [-0.3, 0.3]]]
