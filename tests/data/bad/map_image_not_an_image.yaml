# expect: unsupported image format
robot: {model: unicycle}
map: ../maps/bad/not_an_image.yaml
path: {start: [2, 2, 0], goal: [5, 2, 0]}
