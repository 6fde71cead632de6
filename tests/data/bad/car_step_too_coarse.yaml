# expect: path.step: too coarse: a body moves up to 0.1 m in one cell of the path (step 0.1
# The F1TENTH car is 0.31 m wide: 0.1 m per cell is a third of it.
robot: {model: car}
path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 3}], step: 0.1}
