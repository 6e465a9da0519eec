# render: the scene description and the ray tracer; depends on color only.
find_package(tinyobjloader CONFIG REQUIRED)
add_library(imgtool_render STATIC
  camera.cpp
  texture.cpp
  shapes/sphere.cpp
  shapes/plane_box.cpp
  shapes/quadric.cpp
  shapes/polygon.cpp
  shapes/triangle.cpp
  mesh.cpp
  scene_json.cpp
  scene_fields.cpp
  hierarchy.cpp
  bvh.cpp
  bvh4.cpp
  octree.cpp
  intersect.cpp
  intersect_packet.cpp
  packet.cpp
  plan.cpp
  shade.cpp
  sampling.cpp
  tracer.cpp
)
target_include_directories(imgtool_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(imgtool_render
  PUBLIC imgtool_color imgtool_options
  PRIVATE nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader Threads::Threads)
