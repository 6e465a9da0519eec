# The Python module `imgtool` (issue 18): pybind11 over the same libraries and apps/ functions the
# CLI uses. Built into build/<preset>/apps/python/ (imgtool.cpython-*.so with its type stub
# imgtool.pyi); tests/python runs it with the Debian interpreter.
pybind11_add_module(imgtool_python MODULE NO_EXTRAS
  module.cpp
  arrays.cpp
  errors.cpp
  bind_io.cpp
  bind_color.cpp
  bind_gamut.cpp
  bind_metrics.cpp
  bind_codec.cpp
  bind_quantize.cpp
  bind_render.cpp
  bind_bench.cpp
  # the apps/ functions the bindings share with subcommands that are not in imgtool_cli_common
  ../cmd_gamut.cpp
  ../gamut_diagram.cpp
  ../label_font.cpp
  ../cmd_compare.cpp
  ../render_output.cpp
)
set_target_properties(imgtool_python PROPERTIES
  OUTPUT_NAME imgtool
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden)
target_link_libraries(imgtool_python PRIVATE imgtool_options imgtool_cli_common
  imgtool_color imgtool_codec imgtool_quantize imgtool_render
  CLI11::CLI11 nlohmann_json::nlohmann_json PNG::PNG)
target_include_directories(imgtool_python PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(imgtool_python PRIVATE IMGTOOL_VERSION="${PROJECT_VERSION}")
# image files beyond PNG/PNM are read through the OpenImageIO module
add_dependencies(imgtool_python imgtool_oiio)
# The stub beside the module, where type checkers and IDEs look for it.
add_custom_command(TARGET imgtool_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/imgtool.pyi
          ${CMAKE_CURRENT_BINARY_DIR}/imgtool.pyi)
set(IMGTOOL_PYTHON_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "where the imgtool Python module is built")
