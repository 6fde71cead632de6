name: plan_depot
map: map.yaml
robot:
  model: unicycle
  bodies:
    - {frame: robot, polygon: [[-0.205, -0.155], [0.077, -0.155], [0.077, 0.155], [-0.205, 0.155]]}
path:
  start: [2.0, 2.0, 0.0]
  goal: [10.0, 2.5, 0.0]
  planner: {time_limit: 2.0, turning_radius: 0.5, reverse: true, seed: 7}
  step: 0.05
