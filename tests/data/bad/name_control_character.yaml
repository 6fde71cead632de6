# expect: name: contains the control character U+0007
name: "bell\a"
robot: {model: unicycle}
path:
  start: [0, 0, 0]
  segments:
    - {inputs: [1.0, 0.0], length: 2.0}
