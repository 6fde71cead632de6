# Issue 20: `samples` that slide sideways: a unicycle moving along its own y axis
# (max |u_perp| 1), reported `collision_free`.
robot:
  model: unicycle
path:
  samples:
    - [0.0, 0.0, 0.0]
    - [0.0, 1.0, 0.0]
    - [0.0, 2.0, 0.0]
    - [0.0, 3.0, 0.0]
    - [0.0, 4.0, 0.0]
