# Issue 20: an invalid UTF-8 `name` gives exit 3 after a success result.json.
name: "café"
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 3.0}
simulation: {timeout: 20.0}
