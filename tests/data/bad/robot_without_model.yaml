# expect: robot.model: missing required key
robot: {l_r: 0.5}
path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
