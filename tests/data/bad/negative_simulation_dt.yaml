# expect: simulation.dt: must be positive (got -0.02)
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
simulation: {dt: -0.02}
