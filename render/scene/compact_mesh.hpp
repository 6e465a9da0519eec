// The storage of a model's triangles (an OBJ file, a tessellated parametric surface), shared
// by every instance of it: indexed vertices with float positions, normals and texture
// coordinates, one material for the whole mesh. A triangle costs 12 bytes of indices plus its
// share of the vertices (a closed mesh has about half as many vertices as triangles: about
// 14 bytes of positions and normals), against 200 bytes for a world-space Triangle record.
//
// Precision: positions are rounded to float once, when the mesh is made; every use (the ray
// tracer's instance BVH, the flattened world-space copies, the rasterizer) widens the same
// float values exactly to double, so neighbouring triangles still share bit-identical
// vertices and the watertight ray/triangle test stays watertight.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "render/scene/scene.hpp"

namespace imgtool::render {

struct CompactMesh {
    using Float3 = std::array<float, 3>;
    std::vector<Float3> positions;
    std::vector<Float3> normals;                 // one per position when smooth, else empty
    std::vector<std::array<float, 2>> uvs;       // one per position, or empty (all zero)
    std::vector<std::array<std::uint32_t, 3>> faces;  // vertex indices, counter-clockwise
    int material = 0;                            // of every triangle

    std::size_t size() const { return faces.size(); }
    bool empty() const { return faces.empty(); }
    bool smooth() const { return !normals.empty(); }
    Vec3 position(std::uint32_t v) const { return {positions[v][0], positions[v][1], positions[v][2]}; }
    Vec3 normal(std::uint32_t v) const { return {normals[v][0], normals[v][1], normals[v][2]}; }
    // Triangle i expanded to a (double) Triangle record: the flattened copies and the rasterizer.
    Triangle triangle(std::size_t i) const;
    // Bytes held (capacities).
    std::size_t bytes() const;
    // `for (const Triangle& t : mesh)`: the triangles expanded one by one.
    struct Iterator {
        const CompactMesh* mesh;
        std::size_t i;
        Triangle operator*() const { return mesh->triangle(i); }
        Iterator& operator++() {
            ++i;
            return *this;
        }
        bool operator!=(const Iterator& o) const { return i != o.i; }
    };
    Iterator begin() const { return {this, 0}; }
    Iterator end() const { return {this, faces.size()}; }

    // The mesh of `tris` (all of one material, all smooth or all flat): vertices equal after the
    // rounding to float (position, normal and uv bit for bit) are stored once. Invalid
    // (non-finite) values are the caller's to reject before.
    static CompactMesh from_triangles(const std::vector<Triangle>& tris);
};

// Object-space box of the mesh's vertices that are used by a face.
Aabb mesh_bounds(const CompactMesh& mesh);

}  // namespace imgtool::render
