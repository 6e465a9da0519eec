imgtool_add_test(color_test
  test_util.cpp
  sample_type_test.cpp
  image_test.cpp
  image_convert_test.cpp
  file_io_test.cpp
  image_io_test.cpp
  metrics_test.cpp
  ssim_test.cpp
  colorimetry_test.cpp
  lab_delta_e_test.cpp
  transfer_test.cpp
  LIBS imgtool_color)
