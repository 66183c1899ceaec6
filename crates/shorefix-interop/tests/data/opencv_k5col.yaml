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
   rows: 5
   cols: 1
   dt: d
   data: [ 0.081000000000000003, -0.20999999999999999,
       -0.00029999999999999997, 0.00069999999999999999,
       0.051999999999999998 ]
avg_reprojection_error: 0.28739999999999999
