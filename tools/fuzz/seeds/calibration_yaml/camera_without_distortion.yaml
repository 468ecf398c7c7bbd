%YAML:1.0
---
image_width: 80
image_height: 60
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: f
   data: [ 60., 0., 39.5, 0., 60., 29.5, 0., 0., 1. ]
