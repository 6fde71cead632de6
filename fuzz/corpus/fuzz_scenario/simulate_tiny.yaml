name: simulate_tiny
robot: {model: unicycle}
path:
  start: [0.0, 0.0, 0.0]
  segments: [{inputs: [1.0, 0.0], length: 3.0}]
  step: 0.05
world:
  obstacles: [[[1.5, 0.45], [1.8, 0.45], [1.8, 0.75], [1.5, 0.75]]]
sensor: {body: robot, pose: [0.3, 0.0, 0.0], fov: 3.14159, beams: 61, range: 3.0, noise: 0.0, rate: 5.0}
simulation: {dt: 0.05, timeout: 20.0, speed: 0.5, seed: 3}
