# Tests of the rasterizer (render/raster): transforms and clipping, the GL lighting equation, the
# context and pipeline (fill rule, primitives, interpolation, determinism), and comparisons with
# Mesa's OpenGL (OSMesa) on the same geometry.
imgtool_add_test(raster_math_test transform_test.cpp clip_test.cpp clip2d_test.cpp
  LIBS imgtool_render imgtool_color)
imgtool_add_test(raster_lighting_test lighting_test.cpp LIBS imgtool_render imgtool_color)

# The rasterizer against Mesa's OpenGL (OSMesa, llvmpipe) through the reference of the bench,
# apps/bench/osmesa_reference (PkgConfig::OSMESA comes from apps/CMakeLists.txt); without OSMesa
# its stand-in is compiled and every comparison skips with "OSMesa not installed".
if(OSMESA_FOUND AND TARGET PkgConfig::OSMESA)
  imgtool_add_test(raster_gl_test gl_compare_test.cpp fragment_ops_test.cpp texture_gl_test.cpp ${PROJECT_SOURCE_DIR}/apps/bench/osmesa_reference.cpp
    LIBS imgtool_render imgtool_color PkgConfig::OSMESA)
else()
  imgtool_add_test(raster_gl_test gl_compare_test.cpp fragment_ops_test.cpp texture_gl_test.cpp ${PROJECT_SOURCE_DIR}/apps/bench/osmesa_reference_none.cpp
    LIBS imgtool_render imgtool_color)
endif()

# The context and pipeline: fill rule, primitives, state, lists, depth, interpolation, threads.
imgtool_add_test(raster_test context_test.cpp texture_unit_test.cpp span_shader_test.cpp LIBS imgtool_render imgtool_color)

# The renderer of the shared scenes: agreement with the ray tracer, every shipped scene,
# adaptive tessellation, statistics, errors, golden images (tolerance PSNR ≥ 40 dB).
imgtool_add_test(raster_scene_test scene_renderer_test.cpp golden_test.cpp ../../color/test_util.cpp
  LIBS imgtool_render imgtool_color)
target_include_directories(raster_scene_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/color
  ${PROJECT_SOURCE_DIR}/tests/render)

# Vector output (SVG, EPS) of feedback mode and its painter's order: the SVG read back by
# libxml2, the order against a depth buffer, the EPS through Ghostscript where installed.
find_package(LibXml2 REQUIRED)
imgtool_add_test(raster_vector_test vector_output_test.cpp LIBS imgtool_render imgtool_color LibXml2::LibXml2)
