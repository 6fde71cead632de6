# expect: sensor.body: unknown body "trailer" for model unicycle
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
sensor: {body: trailer}
