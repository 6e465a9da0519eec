// Triangle meshes: Wavefront OBJ files through tinyobjloader (polygons are triangulated by the
// loader), and tessellated parametric surfaces F(u, v) whose vertex normals are
// ∂F/∂u × ∂F/∂v.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "color/core/error.hpp"
#include "render/scene/compact_mesh.hpp"

namespace imgtool::render {

// The mesh (render/scene/compact_mesh.hpp) of an OBJ file with `material` on every triangle. `smooth` uses the file's vertex
// normals (or, when it has none, area-weighted averages of the face normals); degenerate
// (zero-area) triangles are dropped. Errors: missing file, parse errors, no triangles.
Result<std::shared_ptr<const CompactMesh>> load_obj(const std::string& path, bool smooth, int material);

using SurfaceFn = std::function<Vec3(double u, double v)>;
// Tessellates F over [u0,u1]×[v0,v1] into nu×nv quads (2 triangles each); normals from the
// cross product of the partial derivatives, by central differences.
std::shared_ptr<const CompactMesh> tessellate(const SurfaceFn& f, double u0, double u1, double v0, double v1,
                                              int nu, int nv, int material);

}  // namespace imgtool::render
