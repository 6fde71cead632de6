# expect: deformation.max_iterations: 
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
deformation: {max_iterations: 1e12}
