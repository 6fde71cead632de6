# expect: maps/bad/no_such_image.pgm: file not found
robot: {model: unicycle}
map: ../maps/bad/missing_image.yaml
path: {start: [2, 2, 0], goal: [5, 2, 0]}
