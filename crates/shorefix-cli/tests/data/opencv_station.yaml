%YAML:1.0
---
image_width: 1920
image_height: 1080
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1800.5, 0., 959.5, 0., 1801.25, 539.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.12, 0.035000000000000003, 0.00020000000000000001,
       -0.00029999999999999997, -0.0040000000000000001 ]
rvec: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 1.520598215791636, -1.04020106846142, 0.84099452294335075 ]
tvec: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -81478.444576310896, 180249.14268381416, -921683.87727301999 ]
