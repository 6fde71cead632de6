name: trailer_reverse
robot:
  model: trailer
  l_r: 0.65
  l_t: 0.90
path:
  start: [0.0, 0.0, 0.0, 0.0]            # where the reversing manoeuvre ends
  segments:
    - {inputs: [1.0, 0.0], length: 3.0}
    - {inputs: [1.0, 0.3], length: 3.0}  # a left curve (a right one seen while reversing)
    - {inputs: [1.0, 0.0], length: 2.0}
  reversed: true
world:
  obstacles:
    - [[1.6, 0.05], [2.0, 0.05], [2.0, 0.45], [1.6, 0.45]]   # the unexpected box
sensor: {body: trailer, pose: [-1.3, 0.0, 3.14159], fov: 3.14159, beams: 181, range: 6.0, noise: 0.01, rate: 10.0}
simulation: {dt: 0.02, timeout: 120.0, speed: 0.3}
deformation: {fourier_order: 4}
