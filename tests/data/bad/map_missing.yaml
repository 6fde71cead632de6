# expect: map: 
robot: {model: unicycle}
map: no_such_map.yaml
path: {start: [0, 0, 0], goal: [1, 0, 0]}
