# A path given as samples (uniform in s); theta jumps by 2 pi and is unwrapped on load. The
# robot drives along -x, its heading swinging by 0.08 rad either side of pi: admissible, and
# 0.1 m between rows (the reader refuses rows farther apart than a quarter of the body).
robot:
  model: unicycle
path:
  samples:
    - [0.0, 0.0, 3.1]
    - [-0.1, 0.0, -3.1]
    - [-0.2, 0.0, 3.1]
  length: 0.2
