# expect: path: missing required key
robot: {model: unicycle}
