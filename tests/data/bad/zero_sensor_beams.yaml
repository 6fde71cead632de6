# expect: sensor.beams: must be an integer in [1, 100000] (got 0)
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
sensor: {beams: 0}
