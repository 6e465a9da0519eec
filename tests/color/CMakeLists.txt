imgtool_add_test(color_test
  test_util.cpp
  sample_type_test.cpp
  image_test.cpp
  image_convert_test.cpp
  file_io_test.cpp
  image_io_test.cpp
  metrics_test.cpp
  ssim_test.cpp
  parallel_test.cpp
  colorimetry_test.cpp
  lab_delta_e_test.cpp
  transfer_test.cpp
  color_models_test.cpp
  space_registry_test.cpp
  gamut_test.cpp
  image_color_test.cpp
  ocio_config_test.cpp
  ocio_test.cpp
  LIBS imgtool_color PkgConfig::OCIO GTest::gmock)
# Lab is compared with lcms2 when it is installed (ocio_test.cpp skips with a message otherwise).
if(LCMS2_FOUND)
  target_link_libraries(color_test PRIVATE PkgConfig::LCMS2)
  target_compile_definitions(color_test PRIVATE IMGTOOL_HAVE_LCMS2=1)
endif()
