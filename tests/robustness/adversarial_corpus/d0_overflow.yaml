# Issue 20: a d0 whose 1/d0^2 overflows gives a NaN direction, reported as rank_deficient
# with the advice to raise fourier_order.
robot:
  model: unicycle
path:
  start: [0.0, 0.0, 0.0]
  segments:
    - {inputs: [1.0, 0.0], length: 6.0}
obstacles:
  polygons: [[[2.8, -0.1], [3.2, -0.1], [3.2, 0.4], [2.8, 0.4]]]
deformation:
  d0: 1.0e-160
  d1: 0.6
