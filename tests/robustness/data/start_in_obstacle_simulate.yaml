# A given path whose start lies inside an obstacle, run closed loop: simulate must end with a
# status other than goal_reached (exit 1) and write trace.json saying so.
robot: {model: unicycle}
path: {start: [0.0, 0.0, 0.0], segments: [{inputs: [1.0, 0.0], length: 3.0}], step: 0.05}
obstacles:
  points: [[0.1, 0.0]]
sensor: {beams: 31, range: 3.0, rate: 5.0}
simulation: {dt: 0.05, timeout: 10.0, speed: 0.5, seed: 1}
