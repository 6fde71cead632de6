{"name": "json-style",
 "robot": {"model": "trailer", "l_r": 0.5, "l_t": 1.0},
 "path": {"start": [0, 0, 0, 0], "segments": [{"inputs": [1, 0], "length": 8}], "step": 0.04},
 "obstacles": {"points": [[4.0, 0.15]], "spacing": 0.05},
 "deformation": {"fourier_order": 2, "direction": "optimal", "inside": "zero",
                 "decoupled_correction": false, "time_budget": null}}
