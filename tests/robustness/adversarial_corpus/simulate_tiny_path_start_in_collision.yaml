# Found by the adversarial generator (seed 20, case 2, reduced by hand): a one-cell path of
# length 1e-9 whose start touches an obstacle point. `simulate` died of SIGSEGV (exit 139) in
# ReactiveNavigator::collides -> Deformer::clearance -> KinematicModel::framePose; with a
# length of 0.01 it ends `collision`, exit 1. deform: endpoint_in_collision, exit 1.
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [0.5, 0.1], length: 1.0e-9}
obstacles:
  points:
    - [0.0, 0.05]
