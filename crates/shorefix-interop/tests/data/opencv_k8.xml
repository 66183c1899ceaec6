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
  <cols>8</cols>
  <dt>d</dt>
  <data>
    0.34999999999999998 -0.12 0.00020000000000000001 -0.0001
    0.010999999999999999 0.41999999999999998 -0.080000000000000002
    0.014999999999999999</data></distortion_coefficients>
<avg_reprojection_error>0.28739999999999999</avg_reprojection_error>
<rvec type_id="opencv-matrix">
  <rows>3</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    0.10000000000000001 -0.25 1.5</data></rvec>
<tvec type_id="opencv-matrix">
  <rows>3</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    12.5 -3.25 100.</data></tvec>
</opencv_storage>
