# BARN world 150 (Perille et al. 2020, the ICRA BARN Navigation Challenge): a Jackal with a
# 270-degree laser and NO map leaves its pen through a field of cylinders to a goal 10 m away.
# world.map is the true world, which only the simulation knows; the robot plans on its first
# scan, then deforms and replans on what its laser shows it. The goal [x, y] leaves the
# heading to the planner; it is reached within 1 m (goal_tolerance).
#   build/pathdeform simulate examples/barn_world_150.yaml --out out/barn_150
# All 30 shared worlds: build/pathdeform barn ../shared/data/barn --out out/barn
# Map: ../shared/data/barn/world_150.yaml, derived from Daffan/the-barn-challenge @ bf5a226f
# (MIT) (see ../shared/data/barn/README.md).
name: barn_world_150
robot:
  model: unicycle
  bodies: [{frame: robot, polygon: [[-0.229, -0.208], [0.229, -0.208], [0.229, 0.208], [-0.229, 0.208]]}]
world: {map: ../../shared/data/barn/world_150.yaml}
path: {start: [-2.25, 3.0, 1.57], goal: [-2.25, 13.0]}
sensor: {body: robot, pose: [0.055, 0.0, 0.0], fov: 4.71239, beams: 720, range: 30.0, noise: 0.01, rate: 10.0}
simulation: {dt: 0.02, timeout: 100.0, speed: 1.0, goal_tolerance: 1.0}
