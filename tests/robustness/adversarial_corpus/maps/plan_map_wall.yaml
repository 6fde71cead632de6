image: plan_map_wall.pgm
resolution: 0.05
origin: [-7.705051408387012, -8.228401813587745, 0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
