%YAML:1.0
---
calibration_time: "Thu Dec 17 09:00:00 2026"
image_width: 2048
image_height: 1536
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1450.1234567890001, 0., 1023.75, 0., 1449.987654321,
       767.29999999999995, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 14
   dt: d
   data: [ 0.10000000000000001, -0.050000000000000003,
       -0.00020000000000000001, 0.0001, 0.0030000000000000001, 0., 0.,
       0., 0., 0., 0., 0., 0., 0. ]
avg_reprojection_error: 0.28739999999999999
