# expect: path.step: too coarse for these inputs: theta turns by 4 rad in one step
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 100], length: 2}], step: 0.04}
