# Issue 20: `simulate` has no wall-clock guard: 10^6 steps (the limit) of a robot that cannot
# reach its goal (a wall across the way) at a tiny dt.
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 6.0}
world:
  obstacles: [[[2.9, -3.0], [3.1, -3.0], [3.1, 3.0], [2.9, 3.0]]]
simulation: {dt: 0.0001, timeout: 100.0, blocked_timeout: 1000.0}
