# expect: path.planner.radius: unknown key
robot: {model: unicycle}
path: {start: [0, 0, 0], goal: [5, 0, 0], planner: {radius: 1.0}}
