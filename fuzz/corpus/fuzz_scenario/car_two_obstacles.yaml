name: car_two_obstacles
robot:
  model: car
  wheelbase: 0.3302
  max_steering: 0.4189
  # body: the default F1TENTH box, 0.58 x 0.31 m about the rear axle.
path:
  start: [0.0, 0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 10.0}
  step: 0.04
obstacles:                      # the known map: corridor walls 2 m apart
  polygons:
    - [[-1.0, 1.0], [11.0, 1.0], [11.0, 1.2], [-1.0, 1.2]]
    - [[-1.0, -1.2], [11.0, -1.2], [11.0, -1.0], [-1.0, -1.0]]
world:
  obstacles:
    - [[3.0, -0.05], [3.4, -0.05], [3.4, 0.35], [3.0, 0.35]]      # left of the path
    - [[6.5, -0.3], [6.9, -0.3], [6.9, 0.08], [6.5, 0.08]]        # right of the path
sensor: {body: robot, pose: [0.3, 0.0, 0.0], fov: 4.71239, beams: 271, range: 8.0, noise: 0.01, rate: 10.0}
simulation: {dt: 0.02, timeout: 120.0, speed: 0.5}
