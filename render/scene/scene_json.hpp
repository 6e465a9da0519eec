// Parser of the JSON scene format (render/scene/SCENE.md). Every error names the JSON path of the
// offending value ("scene.objects[3].radius: expected a number"); unknown keys, wrong types,
// unknown names, missing files and degenerate geometry are errors, never ignored.
#pragma once

#include <string>

#include "color/core/error.hpp"
#include "render/scene/scene.hpp"

namespace imgtool::render {

// Parses scene text; relative file names (meshes, textures) are resolved against `base_dir`;
// `name` is the file name used in errors.
Result<SceneDesc> parse_scene(const std::string& text, const std::string& name,
                              const std::string& base_dir);
// Reads and parses a scene file.
Result<SceneDesc> load_scene(const std::string& path);

struct FlattenOptions {
    // Meshes of at least kMinInstanceTriangles triangles become MeshInstances (one shared
    // object-space copy, placed by the instance's transform, traced in its own space by the ray
    // tracer) instead of world-space copies per instance. The rasterizer and everything else
    // take the fully flattened scene (the default).
    bool instance_meshes = false;
    static constexpr std::size_t kMinInstanceTriangles = 16;
};

// One frame of the described scene, flattened to world space (render/scene/hierarchy.cpp).
Result<Scene> scene_at_frame(const SceneDesc& desc, double frame, const FlattenOptions& options = {});

}  // namespace imgtool::render
