# expect: path.segments[0].inputs[1]: not a finite number (got -.inf)
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, -.inf], length: 2}]}
