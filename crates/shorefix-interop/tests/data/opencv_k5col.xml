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
  <rows>5</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    0.081000000000000003 -0.20999999999999999 -0.00029999999999999997
    0.00069999999999999999 0.051999999999999998</data></distortion_coefficients>
<avg_reprojection_error>0.28739999999999999</avg_reprojection_error>
</opencv_storage>
