# expect: image too large
robot: {model: unicycle}
map: ../maps/bad/huge_pgm.yaml
path: {start: [2, 2, 0], goal: [5, 2, 0]}
