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
)
target_include_directories(imgtool_color PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imgtool_color
  PUBLIC imgtool_options
  PRIVATE PkgConfig::OIIO)
