# expect: path.planner.step: at least 0.001 for a planned path
robot: {model: unicycle}
path: {start: [0, 0, 0], goal: [5, 0, 0], planner: {step: 1e-7}}
