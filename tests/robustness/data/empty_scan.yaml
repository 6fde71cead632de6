# An empty scan: no obstacle at all. The path is collision-free as given (exit 0).
robot: {model: unicycle}
path: {start: [0.0, 0.0, 0.0], segments: [{inputs: [1.0, 0.2], length: 3.0}]}
obstacles: {points: [], polygons: []}
simulation: {dt: 0.05, timeout: 20.0, speed: 0.5, seed: 1}
