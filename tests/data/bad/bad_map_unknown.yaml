# expect: map_unknown: unknown value "maybe" (expected occupied or free)
robot: {model: unicycle}
map: ../../../../shared/data/maps/nav2_depot/depot.yaml
map_unknown: maybe
path: {start: [2, 2, 0], goal: [5, 2, 0]}
