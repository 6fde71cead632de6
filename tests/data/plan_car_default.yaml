# An F1TENTH car planned with the documented defaults: no planner.turning_radius, so the
# planner uses the car's own minimum, wheelbase / tan(max_steering) = 0.742 m. A U-turn
# around a box in a 10 m x 8 m hall.
name: plan_car_default
robot:
  model: car
  bodies:
    - {frame: robot, polygon: [[-0.125, -0.155], [0.455, -0.155], [0.455, 0.155], [-0.125, 0.155]]}
path:
  start: [1.0, 1.5, 0.0, 0.0]
  goal: [1.0, 6.5, 3.14159265358979, 0.0]
  planner: {time_limit: 5.0, seed: 3}
obstacles:
  polygons:
    - [[0.0, 3.5], [6.0, 3.5], [6.0, 4.5], [0.0, 4.5]]
    - [[-0.5, -0.5], [10.5, -0.5], [10.5, 0.0], [-0.5, 0.0]]
    - [[-0.5, 8.0], [10.5, 8.0], [10.5, 8.5], [-0.5, 8.5]]
