# expect: not valid UTF-8 at line 2, column 11 (byte
name: "café"
robot: {model: unicycle}
path: {start: [0, 0, 0], segments: [{inputs: [1, 0], length: 2}]}
