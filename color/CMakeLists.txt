# color: the base library — Image, sample types, colour-space tags, conversions, file I/O, metrics.
add_library(imgtool_color STATIC
  core/error.cpp
  core/sample_type.cpp
  core/color_space.cpp
  core/image.cpp
  core/large_buffer.cpp
  core/image_convert.cpp
  core/file_io.cpp
  core/image_io.cpp
  core/pnm_io.cpp
  core/png_io.cpp
  core/module_loader.cpp
  core/oiio_loader.cpp
  core/metrics.cpp
  core/ssim.cpp
  core/parallel.cpp
  transfer.cpp
  chromaticity.cpp
  spectral.cpp
  rgb_space.cpp
  lab.cpp
  delta_e.cpp
  device_models.cpp
  model_registry.cpp
  gamut.cpp
  image_color.cpp
  image_difference.cpp
  ocio.cpp
)
target_include_directories(imgtool_color PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imgtool_color
  PUBLIC imgtool_options ${CMAKE_DL_LIBS}
  PRIVATE PNG::PNG PkgConfig::OCIO Threads::Threads TBB::tbb)

# OpenImageIO lives in a module that image_io.cpp dlopen()s on first use (see
# core/detail/oiio_backend.hpp): linking it into the programs would load its whole dependency
# stack at every start. The module sits beside the imgtool executable in the build tree, and in
# lib/imgtool/ of an install; module_loader.cpp also knows this folder for the test programs.
set(IMGTOOL_MODULE_DIR ${CMAKE_BINARY_DIR}/apps CACHE INTERNAL "where imgtool's modules are built")
add_library(imgtool_oiio MODULE core/oiio_backend.cpp core/exr_header_guard.cpp)
target_link_libraries(imgtool_oiio PRIVATE imgtool_color PkgConfig::OIIO)
set_target_properties(imgtool_oiio PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${IMGTOOL_MODULE_DIR})
set_source_files_properties(core/module_loader.cpp PROPERTIES
  COMPILE_DEFINITIONS "IMGTOOL_MODULE_BUILD_DIR=\"${IMGTOOL_MODULE_DIR}\"")
# The whole-image colour loops select between both sides of piecewise formulas; GCC if-converts
# and vectorises them only when it may assume that FP operations do not trap (no change to any
# computed value).
set_source_files_properties(image_color.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
# Last place ocio.cpp looks for the shipped data/ocio/config.ocio (see color/ocio.hpp).
set_source_files_properties(ocio.cpp PROPERTIES
  COMPILE_DEFINITIONS "IMGTOOL_DATA_DIR=\"${PROJECT_SOURCE_DIR}/data\"")

# The CIE 1931 colour-matching functions are compiled in from the one data file that ships them:
# each data row "nm,x,y,z" becomes "{nm, x, y, z},".
set(IMGTOOL_CMF_CSV ${PROJECT_SOURCE_DIR}/data/color/cie1931_2deg_5nm.csv)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${IMGTOOL_CMF_CSV})
file(STRINGS ${IMGTOOL_CMF_CSV} _cmf_rows REGEX "^[0-9]")
set(_cmf_inc "")
foreach(_row IN LISTS _cmf_rows)
  string(APPEND _cmf_inc "{${_row}},\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/cie1931_cmf.inc CONTENT "${_cmf_inc}")
target_include_directories(imgtool_color PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
