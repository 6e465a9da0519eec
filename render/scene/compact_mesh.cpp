// Indexed float meshes (see compact_mesh.hpp).
#include "render/scene/compact_mesh.hpp"

#include <cstring>
#include <unordered_map>

namespace imgtool::render {

Triangle CompactMesh::triangle(std::size_t i) const {
    Triangle t{};
    const auto& f = faces[i];
    for (int k = 0; k < 3; ++k) {
        t.p[k] = position(f[k]);
        if (smooth()) t.n[k] = normal(f[k]);
        if (!uvs.empty()) {
            t.uv[k][0] = uvs[f[k]][0];
            t.uv[k][1] = uvs[f[k]][1];
        }
    }
    t.has_normals = smooth();
    t.material = material;
    return t;
}

std::size_t CompactMesh::bytes() const {
    return positions.capacity() * sizeof(Float3) + normals.capacity() * sizeof(Float3) +
           uvs.capacity() * sizeof(uvs[0]) + faces.capacity() * sizeof(faces[0]);
}

namespace {

// A vertex after the rounding to float: position, normal, uv.
struct VertexKey {
    float v[8];
    bool operator==(const VertexKey& o) const { return std::memcmp(v, o.v, sizeof v) == 0; }
};
struct VertexHash {
    std::size_t operator()(const VertexKey& k) const {
        // FNV-1a over the 32 bytes (bit patterns, so -0 and 0 are distinct vertices, harmlessly).
        std::uint64_t h = 1469598103934665603ull;
        const unsigned char* b = reinterpret_cast<const unsigned char*>(k.v);
        for (std::size_t i = 0; i < sizeof k.v; ++i) h = (h ^ b[i]) * 1099511628211ull;
        return std::size_t(h);
    }
};

}  // namespace

CompactMesh CompactMesh::from_triangles(const std::vector<Triangle>& tris) {
    CompactMesh m;
    if (tris.empty()) return m;
    m.material = tris.front().material;
    const bool smooth = tris.front().has_normals;
    bool textured = false;
    for (const Triangle& t : tris)
        for (const auto& uv : t.uv)
            if (uv[0] != 0 || uv[1] != 0) textured = true;
    std::unordered_map<VertexKey, std::uint32_t, VertexHash> index;
    index.reserve(tris.size());
    m.faces.reserve(tris.size());
    for (const Triangle& t : tris) {
        std::array<std::uint32_t, 3> f{};
        for (int k = 0; k < 3; ++k) {
            VertexKey key{};
            for (int a = 0; a < 3; ++a) key.v[a] = float(t.p[k][a]);
            if (smooth)
                for (int a = 0; a < 3; ++a) key.v[3 + a] = float(t.n[k][a]);
            if (textured) {
                key.v[6] = float(t.uv[k][0]);
                key.v[7] = float(t.uv[k][1]);
            }
            auto [it, inserted] = index.try_emplace(key, std::uint32_t(m.positions.size()));
            if (inserted) {
                m.positions.push_back({key.v[0], key.v[1], key.v[2]});
                if (smooth) m.normals.push_back({key.v[3], key.v[4], key.v[5]});
                if (textured) m.uvs.push_back({key.v[6], key.v[7]});
            }
            f[std::size_t(k)] = it->second;
        }
        m.faces.push_back(f);
    }
    m.positions.shrink_to_fit();
    m.normals.shrink_to_fit();
    m.uvs.shrink_to_fit();
    return m;
}

Aabb mesh_bounds(const CompactMesh& mesh) {
    Aabb b;
    for (const auto& f : mesh.faces)
        for (std::uint32_t v : f) b.extend(mesh.position(v));
    return b;
}

}  // namespace imgtool::render
