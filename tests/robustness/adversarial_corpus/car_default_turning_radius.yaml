# Issue 20: a car with the documented defaults: planner.turning_radius 0.8 m is below the
# car's own minimum (wheelbase / tan(max_steering) = 0.919 m), so a plan fails today.
robot:
  model: car
path:
  start: [0.0, 0.0, 0.0, 0.0]
  goal: [5.0, 2.0, 0.0, 0.0]
  planner: {time_limit: 1.0}
simulation: {timeout: 40.0}
