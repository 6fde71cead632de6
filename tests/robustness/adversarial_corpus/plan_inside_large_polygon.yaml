# Issue 20: planning inside a large known polygon: `planned` with "clearance 4.6 m".
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  goal: [4.0, 1.0, 0.0]
  planner: {time_limit: 1.0}
obstacles:
  polygons: [[[-10.0, -10.0], [10.0, -10.0], [10.0, 10.0], [-10.0, 10.0]]]
