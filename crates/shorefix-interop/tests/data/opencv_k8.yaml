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
   cols: 8
   dt: d
   data: [ 0.34999999999999998, -0.12, 0.00020000000000000001, -0.0001,
       0.010999999999999999, 0.41999999999999998, -0.080000000000000002,
       0.014999999999999999 ]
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
