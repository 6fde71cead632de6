# expect: path.planner.step: too coarse for a planned path of this robot (got 0.5
robot: {model: unicycle}
path: {start: [0, 0, 0], goal: [5, 0, 0], planner: {step: 0.5}}
