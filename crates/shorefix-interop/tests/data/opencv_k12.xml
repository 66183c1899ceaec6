<?xml version="1.0"?>
<opencv_storage>
<calibration_time>"Thu Dec 17 09:00:00 2026"</calibration_time>
<image_width>1920</image_width>
<image_height>1080</image_height>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    2200. 0. 959.5 0. 2201.25 539.5 0. 0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>12</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    -0.20000000000000001 0.050000000000000003 0.0001
    0.00020000000000000001 -0.01 0.10000000000000001 0.02
    -0.0030000000000000001 0. 0. 0. 0.</data></distortion_coefficients>
<avg_reprojection_error>0.28739999999999999</avg_reprojection_error>
</opencv_storage>
