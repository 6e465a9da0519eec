# color: the base library — Image, sample types, colour-space tags, conversions, file I/O, metrics.
add_library(imgtool_color STATIC
  error.cpp
  sample_type.cpp
  color_space.cpp
  image.cpp
  image_convert.cpp
  file_io.cpp
  image_io.cpp
  exr_header_guard.cpp
  metrics.cpp
  ssim.cpp
  transfer.cpp
  chromaticity.cpp
  spectral.cpp
  rgb_space.cpp
  lab.cpp
  delta_e.cpp
)
target_include_directories(imgtool_color PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imgtool_color
  PUBLIC imgtool_options
  PRIVATE PkgConfig::OIIO)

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
