# expect: path.samples: not admissible: |u_perp| = 1 between samples 0 and 1
# A unicycle moving along its own y axis: wheels cannot do that.
robot: {model: unicycle}
path: {samples: [[0, 0, 0], [0, 0.1, 0], [0, 0.2, 0], [0, 0.3, 0]]}
