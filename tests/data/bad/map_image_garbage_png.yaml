# expect: maps/bad/garbage.png: corrupt PNG
robot: {model: unicycle}
map: ../maps/bad/garbage_png.yaml
path: {start: [2, 2, 0], goal: [5, 2, 0]}
