# A map whose resolution makes every cell a point (tests/data/bad/map_absurd_resolution.yaml).
image: ../../maps/tiny.pgm
resolution: 1e-30
origin: [1.0, 2.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
