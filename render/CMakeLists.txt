# render: the scene description (scene/) and the renderers of it (ray/: the ray tracer;
# raster/: the rasterizer, a later issue); depends on color only.
find_package(tinyobjloader CONFIG REQUIRED)
add_library(imgtool_render STATIC
  # scene/: the format and what both renderers share
  scene/camera.cpp
  scene/texture.cpp
  scene/mesh.cpp
  scene/polygon.cpp
  scene/scene_json.cpp
  scene/scene_fields.cpp
  scene/hierarchy.cpp
  # ray/: the Whitted ray tracer
  ray/shapes/sphere.cpp
  ray/shapes/plane_box.cpp
  ray/shapes/quadric.cpp
  ray/shapes/polygon.cpp
  ray/shapes/triangle.cpp
  ray/bvh.cpp
  ray/bvh4.cpp
  ray/octree.cpp
  ray/intersect.cpp
  ray/intersect_packet.cpp
  ray/packet.cpp
  ray/plan.cpp
  ray/shade.cpp
  ray/sampling.cpp
  ray/tracer.cpp
)
target_include_directories(imgtool_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imgtool_render
  PUBLIC imgtool_color imgtool_options
  PRIVATE nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader Threads::Threads)
