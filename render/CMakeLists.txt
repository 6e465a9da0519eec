# render: the scene description (scene/) and the renderers of it (ray/: the ray tracer;
# raster/: the rasterizer); depends on color only.
find_package(tinyobjloader CONFIG REQUIRED)
add_library(imgtool_render STATIC
  # scene/: the format and what both renderers share
  scene/camera.cpp
  scene/texture.cpp
  scene/mipmap.cpp
  scene/mesh.cpp
  scene/compact_mesh.cpp
  scene/polygon.cpp
  scene/scene_json.cpp
  scene/scene_fields.cpp
  scene/hierarchy.cpp
  scene/simulation.cpp
  scene/simulation_json.cpp
  scene/tessellate.cpp
  scene/tessellate_plane.cpp
  scene/tessellate_quadric.cpp
  scene/tessellate_march.cpp
  # ray/: the Whitted ray tracer
  ray/shapes/sphere.cpp
  ray/shapes/plane_box.cpp
  ray/shapes/quadric.cpp
  ray/shapes/polygon.cpp
  ray/shapes/triangle.cpp
  ray/bvh.cpp
  ray/bvh4.cpp
  ray/triangle_pack_avx2.cpp
  ray/octree.cpp
  ray/intersect.cpp
  ray/intersect_packet.cpp
  ray/packet.cpp
  ray/plan.cpp
  ray/shade.cpp
  ray/sampling.cpp
  ray/tracer.cpp
  # raster/: the OpenGL-1.x-style rasterizer
  raster/gl_types.cpp
  raster/transform.cpp
  raster/clip.cpp
  raster/clip2d.cpp
  raster/lighting.cpp
  raster/context.cpp
  raster/framebuffer.cpp
  raster/assembly.cpp
  raster/geometry.cpp
  raster/vertex_kernels.cpp
  raster/raster_kernels.cpp
  raster/rasterizer.cpp
  raster/fragment.cpp
  raster/span_shader.cpp
  raster/span_shader_avx2.cpp
  raster/simd.cpp
  raster/scene_renderer.cpp
  raster/texture_unit.cpp
  raster/painter.cpp
  raster/vector_output.cpp
)
target_include_directories(imgtool_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imgtool_render
  PUBLIC imgtool_color imgtool_options
  PRIVATE nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader Threads::Threads)
