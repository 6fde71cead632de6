# expect: robot.model: unknown model "tricycle"
robot:
  model: tricycle
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 8.0}

