# Tests of the render library: intersection routines, shading formulas, the scene parser and its
# simulation block, the tracer (determinism, skip-rule statistics, scale robustness, golden images).
imgtool_add_test(render_test
  shapes_test.cpp
  mesh_test.cpp
  shade_test.cpp
  scene_json_test.cpp
  simulation_test.cpp
  tracer_test.cpp
  instance_test.cpp
  packet_test.cpp
  golden_test.cpp
  specular_test.cpp
  analytic_test.cpp
  ../color/test_util.cpp
  LIBS imgtool_render imgtool_color)
target_include_directories(render_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/color)

add_subdirectory(raster)

# Tessellation of the scene's curved and unbounded shapes (render/scene/tessellate).
imgtool_add_test(tessellate_test tessellate_test.cpp LIBS imgtool_render imgtool_color)

# Texture sampling as OpenGL 2.1 defines it, the mip-map pyramid and the texture keys of the
# scene format (render/scene/texture, render/scene/mipmap).
imgtool_add_test(texture_test texture_test.cpp texture_scene_test.cpp LIBS imgtool_render imgtool_color)

# Billboards: the scene keys, the camera-facing quads, the ray tracer's alpha cut (hits and
# shadows) and the rasterizer's alpha test on data/scenes/billboards.json.
imgtool_add_test(billboard_test billboard_test.cpp LIBS imgtool_render imgtool_color)
