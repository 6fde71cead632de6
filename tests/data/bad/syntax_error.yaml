# expect: YAML syntax error at line 4
robot:
  model: trailer
   l_r: [0.5
path: {start: [0, 0, 0, 0]
