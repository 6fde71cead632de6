# Found by the adversarial generator (seed 20, case 189, reduced) in the CI run of this change: a
# 4 x 2.4 cm unicycle whose start overlaps a wall cell of a generated room map while its
# centre is 1.4 cm away. The deformation saw the cell by its centre only and reported
# collision_free (exit 0); with the map's point extent (half a cell's diagonal) the start is
# endpoint_in_collision (exit 1).
robot:
  model: unicycle
  bodies:
    - {frame: robot, polygon: [[-0.02, -0.012], [0.02, -0.012], [0.02, 0.012], [-0.02, 0.012]]}
path:
  start: [-0.8935339592290532, -2.7780217517845855, -300]
  segments:
    - {inputs: [1, 0.3], length: 1e-06}
map: maps/deform_start_on_wall_cell.yaml
