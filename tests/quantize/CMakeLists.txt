imgtool_add_test(quantize_test
  ${PROJECT_SOURCE_DIR}/tests/color/test_util.cpp
  quantize_test_util.cpp
  depth_test.cpp
  histogram_test.cpp
  palette_search_test.cpp
  methods_test.cpp
  dither_test.cpp
  paletted_png_test.cpp
  LIBS imgtool_quantize PNG::PNG)
target_include_directories(quantize_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/color)
