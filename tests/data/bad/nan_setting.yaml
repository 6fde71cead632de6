# expect: deformation.d0: not a finite number (got .NaN)
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
deformation: {d0: .NaN}
