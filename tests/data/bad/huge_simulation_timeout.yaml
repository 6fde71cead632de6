# expect: simulation.dt: too many steps
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
simulation: {timeout: 1e6}
