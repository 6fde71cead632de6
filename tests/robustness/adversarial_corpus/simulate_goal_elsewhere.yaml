# Issue 20: `simulate` reports `goal_reached` 15 m from `path.goal` when the segments end
# elsewhere (the goal is only informative with segments).
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 3.0}
  goal: [3.0, 15.0, 0.0]
simulation: {timeout: 30.0}
