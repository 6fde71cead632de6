# Found by the adversarial generator (seed 20, case 78, reduced): a unicycle planned across a
# generated room map (0.05 m cells, one-cell walls) with `planner.clearance: 0`. `plan` exits 0
# (`planned`, min clearance 0.0106 m to the cells' centres) while the independent checker finds
# the robot's footprint overlapping a wall cell (a map wall is seen only as its cells' centres).
robot:
  model: unicycle
path:
  start: [-4.705051408387012, -4.211256493613625, -2.7358564936885035]
  goal: [8.826010913207247, -5.228401813587745, 1.2443622179188703]
  planner:
    clearance: 0
map: maps/plan_map_wall.yaml
