<?xml version="1.0"?>
<opencv_storage>
<calibration_time>"Thu Dec 17 09:00:00 2026"</calibration_time>
<image_width>1920</image_width>
<image_height>1080</image_height>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>4</cols>
  <dt>d</dt>
  <data>
    2200. 0. 959.5 0. 0. 2201.25 539.5 0. 0. 0. 1. 0.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>1</rows>
  <cols>5</cols>
  <dt>d</dt>
  <data>
    -0.12 0.029999999999999999 0.00014999999999999999
    -0.00025000000000000001 -0.0040000000000000001</data></distortion_coefficients>
<avg_reprojection_error>0.28739999999999999</avg_reprojection_error>
</opencv_storage>
