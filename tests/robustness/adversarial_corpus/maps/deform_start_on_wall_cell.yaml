image: deform_start_on_wall_cell.pgm
resolution: 0.05
origin: [-3.893534003422592, -5.7780217517845855, 0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
