# expect: path.goal: expected 4 numbers for model trailer (or [x, y]: the heading left to the planner) (got 3)
robot: {model: trailer}
path: {start: [0, 0, 0, 0], goal: [5, 0, 0]}
