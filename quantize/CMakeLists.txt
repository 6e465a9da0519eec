# quantize: colour quantization (depth reduction, palettes, mapping, dithering, paletted PNG);
# depends on color only.
add_library(imgtool_quantize STATIC
  palette.cpp
  color_space_map.cpp
  histogram.cpp
  weighted_points.cpp
  popularity.cpp
  median_cut.cpp
  octree.cpp
  kmeans.cpp
  palette_search.cpp
  remap.cpp
  depth.cpp
  quantizer.cpp
  paletted_png.cpp
  swatch.cpp
)
target_link_libraries(imgtool_quantize
  PUBLIC imgtool_color
  PRIVATE PNG::PNG Threads::Threads)
