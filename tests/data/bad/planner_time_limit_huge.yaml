# expect: path.planner.time_limit: at most 3600 s (got 1e300)
robot: {model: unicycle}
path: {start: [0, 0, 0], goal: [5, 0, 0], planner: {time_limit: 1e300}}
