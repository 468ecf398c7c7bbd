%YAML:1.0
---
image_width: 80
image_height: 60
camera_matrix: !!opencv-matrix
   rows: 2
   cols: 3
   dt: d
   data: [ 60., 0., 39.5, 0., 60., 29.5 ]
