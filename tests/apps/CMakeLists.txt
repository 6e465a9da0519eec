# End-to-end tests of the built imgtool binary: exit codes, stdout, stderr and output files.
# cli_run.* runs the binary (fork/exec, stdout and stderr captured separately) in a per-test
# scratch folder; the other files hold the tests, one file per group of subcommands.
imgtool_add_test(cli_test
  cli_run.cpp
  cli_test.cpp
  cli_convert_test.cpp
  cli_compare_test.cpp
  cli_bench_demo_test.cpp
  cli_bench_all_test.cpp
  cli_bench_lossless_test.cpp
  cli_codec_test.cpp
  cli_seq_test.cpp
  cli_color_test.cpp
  cli_render_test.cpp
  cli_frames_test.cpp
  cli_jpeg_test.cpp
  cli_color_convert_test.cpp
  cli_quantize_test.cpp
  cli_formats_test.cpp
  cli_pipeline_test.cpp
  cli_pipeline_frames_test.cpp
  cli_batch_test.cpp
  LIBS imgtool_color nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(cli_test PRIVATE
  IMGTOOL_BINARY="$<TARGET_FILE:imgtool>"
  IMGTOOL_EXPECTED_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_test imgtool)
# Which reference coders the bench module was built with (CMakeLists.txt's pkg-config checks).
foreach(ref CHARLS WEBP JXL AVCODEC)
  if(${ref}_FOUND)
    target_compile_definitions(cli_test PRIVATE IMGTOOL_HAVE_${ref}=1)
  endif()
endforeach()

# The bench module's reference coders in-process.
add_subdirectory(bench)

# `imgtool demo NAME` (the rasterizer's annotated demos) end to end, and the label font of
# apps/label_font.cpp in-process; the demo's SVG is parsed back by libxml2.
find_package(LibXml2 REQUIRED)
imgtool_add_test(cli_raster_demo_test
  cli_run.cpp
  cli_raster_demo_test.cpp
  ${PROJECT_SOURCE_DIR}/apps/label_font.cpp
  LIBS imgtool_color nlohmann_json::nlohmann_json GTest::gmock LibXml2::LibXml2)
target_compile_definitions(cli_raster_demo_test PRIVATE
  IMGTOOL_BINARY="$<TARGET_FILE:imgtool>")
add_dependencies(cli_raster_demo_test imgtool)

# The demo's HTML report opened in headless Chromium through Selenium (Debian's chromium,
# chromium-driver, python3-selenium; scripts/deps.sh): every image loads, every section and table
# is there, no console error; a screenshot is written. Exit 77 = skipped (no browser).
add_test(NAME demo_report_browser
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/demo_report_browser_test.py
    --imgtool $<TARGET_FILE:imgtool> --source ${PROJECT_SOURCE_DIR}
    --work ${CMAKE_BINARY_DIR}/test-tmp/demo_report_browser)
set_tests_properties(demo_report_browser PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 1200 ENVIRONMENT "${IMGTOOL_TEST_ENVIRONMENT}")
