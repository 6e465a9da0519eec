# The bench module's reference coders in-process (apps/bench/reference_*.cpp through the
# imgtool_bench_references library, which carries the IMGTOOL_HAVE_* of the libraries found),
# with the harness they are measured by and the input expansion.
imgtool_add_test(bench_reference_test
  reference_lossless_test.cpp
  ${PROJECT_SOURCE_DIR}/apps/bench/harness.cpp
  ${PROJECT_SOURCE_DIR}/apps/bench/inputs.cpp
  LIBS imgtool_bench_references imgtool_color nlohmann_json::nlohmann_json)
