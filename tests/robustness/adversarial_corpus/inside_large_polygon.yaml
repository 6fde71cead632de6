# Issue 20: a robot inside a large (20 m) known polygon: the deformation and the planner see
# only points on its boundary, 10 m away ("clearance 4.6 m").
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 4.0}
obstacles:
  polygons: [[[-10.0, -10.0], [10.0, -10.0], [10.0, 10.0], [-10.0, 10.0]]]
