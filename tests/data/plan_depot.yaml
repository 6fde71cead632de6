# A unicycle planned on the Nav2 depot map (../shared/data/maps/nav2_depot, Apache-2.0):
# the path is planned first (path.goal, no segments). Used by test_app.cpp and the CLI tests.
name: plan_depot
map: ../../../shared/data/maps/nav2_depot/depot.yaml
robot:
  model: unicycle
  bodies:
    - {frame: robot, polygon: [[-0.205, -0.155], [0.077, -0.155], [0.077, 0.155], [-0.205, 0.155]]}
path:
  start: [2.0, 2.0, 0.0]
  goal: [10.0, 2.5, 0.0]
  planner: {time_limit: 2.0, turning_radius: 0.5, reverse: true, seed: 7}
  step: 0.05
