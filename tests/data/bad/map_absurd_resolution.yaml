# expect: absurd_resolution.yaml: resolution: must be in [1e-4, 100] m per cell (got 1e-30)
robot: {model: unicycle}
map: maps/absurd_resolution.yaml
path: {start: [2, 2, 0], goal: [5, 2, 0]}
