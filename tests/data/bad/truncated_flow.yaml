# expect: YAML syntax error
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], len
