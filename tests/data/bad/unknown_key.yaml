# expect: robot.foo: unknown key
robot:
  model: trailer
  foo: 1
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}

