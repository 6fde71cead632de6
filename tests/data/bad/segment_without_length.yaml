# expect: path.segments[0].length: missing required key
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0]}]}
