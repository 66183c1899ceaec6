%YAML:1.0
---
calibration_time: "Thu Dec 17 09:00:00 2026"
image_width: 1920
image_height: 1080
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 2200., 0., 959.5, 0., 2201.25, 539.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.12, 0.029999999999999999, 0.00014999999999999999,
       -0.00025000000000000001, -0.0040000000000000001 ]
avg_reprojection_error: 0.28739999999999999
rvec: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 0.10000000000000001, -0.25, 1.5 ]
tvec: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 12.5, -3.25, 100. ]
