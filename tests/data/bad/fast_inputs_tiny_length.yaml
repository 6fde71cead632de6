# expect: path.segments[1].inputs: too fast for the step: a body moves up to
robot: {model: unicycle}
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 1.0}
    - {inputs: [1000.0, 0.0], length: 0.005}
obstacles: {points: [[3.0, 0.0]]}
