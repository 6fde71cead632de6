# expect: simulation.dt: must be in [1e-4, 1] s (got 5)
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
simulation: {dt: 5, timeout: 100}
