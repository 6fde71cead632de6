# expect: path.samples[1]: too far from the previous sample: a body moves up to 8 m
# Two rows 8 m apart, through a box between them.
robot: {model: unicycle}
path: {samples: [[0, 0, 0], [8, 0, 0]]}
obstacles: {polygons: [[[3.8, -0.2], [4.2, -0.2], [4.2, 0.2], [3.8, 0.2]]]}
