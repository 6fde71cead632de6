# expect: path.start: missing required key
robot: {model: unicycle}
path: {goal: [5, 0, 0]}
