# The start lies in an occupied cell of the depot map (its thin south wall at y = 0.225):
# `plan` reports start_invalid (exit 1), not bad input.
name: plan_start_occupied
map: ../../../shared/data/maps/nav2_depot/depot.yaml
robot: {model: unicycle}
path:
  start: [5.0, 0.225, 0.0]
  goal: [10.0, 2.5, 0.0]
