%YAML:1.0
---
calibration_time: "Thu Dec 17 09:00:00 2026"
image_width: 1920
image_height: 1080
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.12, 0.029999999999999999, 0.00014999999999999999,
       -0.00025000000000000001, -0.0040000000000000001 ]
avg_reprojection_error: 0.28739999999999999
