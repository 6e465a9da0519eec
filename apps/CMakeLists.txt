# apps: the imgtool executable, the only place that joins color, codec, quantize and render.
#
# The benchmarks and their reference libraries (Embree, TurboJPEG/libjpeg, lcms2, libimagequant,
# OSMesa) are the module imgtool_bench.so, which main.cpp dlopen()s only for `imgtool bench` (and
# --help-all), so every other subcommand starts without loading them; OpenImageIO is
# color/'s module imgtool_oiio.so. Both modules are built beside the executable.

# What the executable and the bench module share.
add_library(imgtool_cli_common OBJECT
  cli.cpp
  image_formats.cpp
  jpeg_options.cpp
  seq_report.cpp
  svg_plot.cpp
  bench/inputs.cpp
  # `imgtool pipeline`'s core (one codec: encode, decode, compare, time), here so that the bench
  # module can run its reference coders through it too.
  pipeline/codec_spec.cpp
  pipeline/pipeline.cpp
  pipeline/references.cpp
)
target_link_libraries(imgtool_cli_common PUBLIC
  imgtool_color imgtool_codec imgtool_quantize imgtool_render
  CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(imgtool
  main.cpp
  cmd_info.cpp
  cmd_convert.cpp
  cmd_compare.cpp
  cmd_codec.cpp
  cmd_seq.cpp
  cmd_quantize.cpp
  cmd_demo.cpp
  demo_extras.cpp
  demo_report/html_page.cpp
  demo_report/report_images.cpp
  demo_report/demo_runs.cpp
  demo_report/demo_report.cpp
  demo_panel.cpp
  label_font.cpp
  raster_demos/raster_demos.cpp
  raster_demos/geometry_demos.cpp
  raster_demos/texture_demos.cpp
  raster_demos/fragment_demos.cpp
  raster_demos/vector_demo.cpp
  cmd_color.cpp
  cmd_gamut.cpp
  gamut_diagram.cpp
  cmd_render.cpp
  render_output.cpp
  cmd_pipeline.cpp
  pipeline/pipeline_input.cpp
  pipeline/pipeline_report.cpp
  pipeline/error_map.cpp
  pipeline/frames.cpp
  pipeline/frames_report.cpp
)
target_link_libraries(imgtool PRIVATE imgtool_cli_common
  imgtool_color imgtool_codec imgtool_quantize imgtool_render
  CLI11::CLI11 nlohmann_json::nlohmann_json PNG::PNG)
target_compile_definitions(imgtool PRIVATE IMGTOOL_VERSION="${PROJECT_VERSION}")
add_dependencies(imgtool imgtool_oiio imgtool_bench)

add_library(imgtool_bench MODULE
  cmd_bench.cpp
  bench/harness.cpp
  bench/bench_io.cpp
  bench/bench_codec.cpp
  bench/reference_codecs.cpp
  bench/reference_lossless.cpp
  bench/bench_seq.cpp
  bench/bench_render.cpp
  bench/embree_reference.cpp
  bench/bench_jpeg.cpp
  bench/reference_jpeg.cpp
  bench/rd_curves.cpp
  bench/bench_color.cpp
  bench/bench_quantize.cpp
  bench/libimagequant_ref.cpp
  bench/bench_startup.cpp
  bench/bench_process.cpp
  bench/bench_raster.cpp
  bench/bench_sim.cpp
  # `imgtool bench`'s area table and `bench all` (summary.md, plots)
  bench/bench_commands.cpp
  bench/bench_all.cpp
  bench/bench_summary.cpp
  bench/bench_plots.cpp
  # the reference rows of `imgtool pipeline` (apps/pipeline/references.hpp)
  bench/pipeline_references.cpp
)
set_target_properties(imgtool_bench PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${IMGTOOL_MODULE_DIR})
target_link_libraries(imgtool_bench PRIVATE imgtool_cli_common
  imgtool_color imgtool_codec imgtool_quantize imgtool_render
  CLI11::CLI11 nlohmann_json::nlohmann_json PNG::PNG)
target_compile_definitions(imgtool_bench PRIVATE IMGTOOL_VERSION="${PROJECT_VERSION}")

# Embree is the reference of `imgtool bench render` (primary-ray throughput); optional.
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND)
  target_link_libraries(imgtool_bench PRIVATE embree)
  target_compile_definitions(imgtool_bench PRIVATE IMGTOOL_HAVE_EMBREE=1)
endif()

# OSMesa (Mesa's off-screen OpenGL, gallium llvmpipe) is the reference of `imgtool bench raster`
# and of tests/render/raster/gl_compare_test.cpp (GLOBAL: the test target links it too); optional:
# without it osmesa_reference_none.cpp stands in and the bench says "OSMesa not installed".
pkg_check_modules(OSMESA IMPORTED_TARGET GLOBAL osmesa)
if(OSMESA_FOUND)
  target_sources(imgtool_bench PRIVATE bench/osmesa_reference.cpp)
  target_link_libraries(imgtool_bench PRIVATE PkgConfig::OSMESA)
  target_compile_definitions(imgtool_bench PRIVATE IMGTOOL_HAVE_OSMESA=1)
else()
  target_sources(imgtool_bench PRIVATE bench/osmesa_reference_none.cpp)
endif()

# libjpeg-turbo (TurboJPEG and libjpeg APIs) as the reference of `bench codec --lossy`.
pkg_check_modules(LIBJPEG IMPORTED_TARGET libjpeg)
if(TURBOJPEG_FOUND AND LIBJPEG_FOUND)
  target_link_libraries(imgtool_bench PRIVATE PkgConfig::TURBOJPEG PkgConfig::LIBJPEG)
  target_compile_definitions(imgtool_bench PRIVATE IMGTOOL_HAVE_TURBOJPEG)
endif()

# The reference lossless coders of `bench codec --lossless` (CharLS, libwebp, libjxl) and FFV1 of
# `bench seq` (libavcodec), each optional: the files are always built, each library's code only
# when pkg-config found it (CMakeLists.txt). A static library (position-independent, for the
# module) so that tests/apps/bench links the same objects and sees the same IMGTOOL_HAVE_*.
add_library(imgtool_bench_references STATIC
  bench/reference_lossless.cpp
  bench/reference_charls.cpp
  bench/reference_webp.cpp
  bench/reference_jxl.cpp
  bench/reference_ffv1.cpp
)
set_target_properties(imgtool_bench_references PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(imgtool_bench_references PUBLIC imgtool_color nlohmann_json::nlohmann_json)
target_include_directories(imgtool_bench_references PUBLIC ${PROJECT_SOURCE_DIR})
foreach(ref CHARLS WEBP JXL AVCODEC)
  if(${ref}_FOUND)
    target_link_libraries(imgtool_bench_references PUBLIC PkgConfig::${ref})
    target_compile_definitions(imgtool_bench_references PUBLIC IMGTOOL_HAVE_${ref}=1)
  endif()
endforeach()
target_link_libraries(imgtool_bench PRIVATE imgtool_bench_references)

# `bench color` compares with lcms2 when it is installed.
if(LCMS2_FOUND)
  target_link_libraries(imgtool_bench PRIVATE PkgConfig::LCMS2)
  target_compile_definitions(imgtool_bench PRIVATE IMGTOOL_HAVE_LCMS2=1)
endif()

# libimagequant is the reference of `bench quantize` (optional: without it the bench runs alone).
pkg_check_modules(IMAGEQUANT IMPORTED_TARGET imagequant)
if(IMAGEQUANT_FOUND)
  target_link_libraries(imgtool_bench PRIVATE PkgConfig::IMAGEQUANT)
endif()

install(TARGETS imgtool RUNTIME DESTINATION bin)
install(TARGETS imgtool_oiio imgtool_bench LIBRARY DESTINATION lib/imgtool)

# The Python module (apps/python/), on by default when pybind11 and NumPy are found for the
# Debian interpreter /usr/bin/python3 (Debian's python3-numpy and python3-pybind11 install for it
# only, not for another python3 first on PATH); -DIMGTOOL_PYTHON=OFF leaves it out.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python of the imgtool module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
set(IMGTOOL_PYTHON_DEFAULT OFF)
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
  set(IMGTOOL_PYTHON_DEFAULT ON)
endif()
option(IMGTOOL_PYTHON "Build the Python module imgtool (apps/python)" ${IMGTOOL_PYTHON_DEFAULT})
if(IMGTOOL_PYTHON)
  if(NOT pybind11_FOUND OR NOT Python3_NumPy_FOUND)
    message(FATAL_ERROR "IMGTOOL_PYTHON needs pybind11 and NumPy (scripts/deps.sh installs them)")
  endif()
  add_subdirectory(python)
else()
  message(STATUS "imgtool: Python module off (IMGTOOL_PYTHON=OFF; on by default when pybind11 and "
                 "NumPy are found for ${Python3_EXECUTABLE})")
endif()
