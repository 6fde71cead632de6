# A path that does not move (zero inputs): every sample is the start. It is not bad input,
# but nothing can be deformed: the run must end with a status, not crash or claim to move.
robot: {model: unicycle}
path: {start: [0.0, 0.0, 0.0], segments: [{inputs: [0.0, 0.0], length: 2.0}]}
obstacles: {points: [[0.6, 0.0]]}
deformation: {max_iterations: 20}
simulation: {dt: 0.05, timeout: 5.0, speed: 0.5, seed: 1}
