# expect: path.goal: not where path.segments end: they end at [4, 0, 0], 15 m
# simulate reported goal_reached 15 m from this goal.
robot: {model: unicycle}
path:
  start: [0, 0, 0]
  goal: [19, 0, 0]
  segments: [{inputs: [1, 0], length: 4}]
