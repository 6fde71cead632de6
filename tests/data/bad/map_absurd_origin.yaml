# expect: absurd_origin.yaml: origin[0]: must be in [-1e6, 1e6] m (got 1e+300)
robot: {model: unicycle}
map: maps/absurd_origin.yaml
path: {start: [2, 2, 0], goal: [5, 2, 0]}
