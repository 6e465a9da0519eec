# apps: the imgtool executable, the only place that joins color, codec, quantize and render.
add_executable(imgtool
  main.cpp
  cli.cpp
  cmd_info.cpp
  cmd_convert.cpp
  cmd_compare.cpp
  cmd_codec.cpp
  cmd_seq.cpp
  cmd_quantize.cpp
  seq_report.cpp
  cmd_bench.cpp
  cmd_demo.cpp
  bench/harness.cpp
  bench/inputs.cpp
  bench/bench_io.cpp
  bench/bench_codec.cpp
  bench/reference_codecs.cpp
  bench/bench_seq.cpp
  bench/bench_quantize.cpp
  bench/libimagequant_ref.cpp
)
target_link_libraries(imgtool PRIVATE
  imgtool_color imgtool_codec imgtool_quantize imgtool_render
  CLI11::CLI11 nlohmann_json::nlohmann_json PNG::PNG)
target_compile_definitions(imgtool PRIVATE IMGTOOL_VERSION="${PROJECT_VERSION}")
# libimagequant is the reference of `bench quantize` (optional: without it the bench runs alone).
pkg_check_modules(IMAGEQUANT IMPORTED_TARGET imagequant)
if(IMAGEQUANT_FOUND)
  target_link_libraries(imgtool PRIVATE PkgConfig::IMAGEQUANT)
endif()
