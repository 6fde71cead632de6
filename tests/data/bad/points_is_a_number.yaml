# expect: obstacles.points: expected a sequence (got "1.0")
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
obstacles: {points: 1.0}
