# expect: path.length: missing, and the x-y polyline of path.samples has no length
robot: {model: unicycle}
path: {samples: [[1, 1, 0], [1, 1, 0], [1, 1, 0]]}
