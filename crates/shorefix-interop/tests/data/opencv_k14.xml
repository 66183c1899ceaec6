<?xml version="1.0"?>
<opencv_storage>
<calibration_time>"Thu Dec 17 09:00:00 2026"</calibration_time>
<image_width>2048</image_width>
<image_height>1536</image_height>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    1450.1234567890001 0. 1023.75 0. 1449.987654321 767.29999999999995
    0. 0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>1</rows>
  <cols>14</cols>
  <dt>d</dt>
  <data>
    0.10000000000000001 -0.050000000000000003 -0.00020000000000000001
    0.0001 0.0030000000000000001 0. 0. 0. 0. 0. 0. 0. 0. 0.</data></distortion_coefficients>
<avg_reprojection_error>0.28739999999999999</avg_reprojection_error>
</opencv_storage>
