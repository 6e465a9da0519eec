// OBJ loading and parametric tessellation (see mesh.hpp).
#include "render/scene/mesh.hpp"

#include <tiny_obj_loader.h>

#include <cmath>
#include <filesystem>
#include <unordered_map>

namespace imgtool::render {

Result<std::shared_ptr<const CompactMesh>> load_obj(const std::string& path, bool smooth, int material) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        return make_error(ErrorKind::file_not_found, "mesh file not found", path);
    }
    tinyobj::ObjReaderConfig cfg;
    cfg.triangulate = true;
    cfg.vertex_color = false;
    cfg.mtl_search_path = std::filesystem::path(path).parent_path().string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, cfg)) {
        std::string e = reader.Error();
        while (!e.empty() && (e.back() == '\n' || e.back() == '\r')) e.pop_back();
        return make_error(ErrorKind::corrupt_data, "cannot parse OBJ: " + e, path);
    }
    const auto& attrib = reader.GetAttrib();
    auto tris = std::make_shared<std::vector<Triangle>>();
    const std::size_t nv = attrib.vertices.size() / 3;
    auto vertex = [&](int i) {
        return Vec3{attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]};
    };
    std::vector<Vec3> accum;  // per-vertex normal sums when the file has none
    bool file_normals = !attrib.normals.empty();
    for (const auto& shape : reader.GetShapes()) {
        const auto& idx = shape.mesh.indices;
        for (std::size_t f = 0; f + 2 < idx.size(); f += 3) {
            Triangle t{};
            bool ok = true;
            for (int k = 0; k < 3; ++k) {
                int vi = idx[f + k].vertex_index;
                if (vi < 0 || std::size_t(vi) >= nv) { ok = false; break; }
                t.p[k] = vertex(vi);
                int ni = idx[f + k].normal_index;
                if (file_normals && ni >= 0 && std::size_t(3 * ni + 2) < attrib.normals.size()) {
                    t.n[k] = normalize(Vec3{attrib.normals[3 * ni], attrib.normals[3 * ni + 1],
                                            attrib.normals[3 * ni + 2]});
                }
                int ti = idx[f + k].texcoord_index;
                if (ti >= 0 && std::size_t(2 * ti + 1) < attrib.texcoords.size()) {
                    t.uv[k][0] = attrib.texcoords[2 * ti];
                    t.uv[k][1] = attrib.texcoords[2 * ti + 1];
                }
            }
            if (!ok) return make_error(ErrorKind::corrupt_data, "face refers to a missing vertex", path);
            Vec3 area = cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
            if (!(dot(area, area) > 0)) continue;  // degenerate: no surface to hit
            t.material = material;
            t.has_normals = smooth;
            tris->push_back(t);
        }
    }
    if (tris->empty()) return make_error(ErrorKind::corrupt_data, "OBJ file has no triangles", path);
    if (smooth && !file_normals) {
        // Area-weighted vertex normals: sum the (unnormalised) face normals at equal positions.
        struct Key { double x, y, z; bool operator==(const Key&) const = default; };
        struct KeyHash {
            std::size_t operator()(const Key& k) const {
                return std::hash<double>()(k.x) ^ (std::hash<double>()(k.y) * 31) ^ (std::hash<double>()(k.z) * 131);
            }
        };
        std::unordered_map<Key, Vec3, KeyHash> sums;
        for (const Triangle& t : *tris) {
            Vec3 n = cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
            for (const Vec3& p : t.p) sums[Key{p.x, p.y, p.z}] += n;
        }
        for (Triangle& t : *tris)
            for (int k = 0; k < 3; ++k) t.n[k] = normalize(sums[Key{t.p[k].x, t.p[k].y, t.p[k].z}]);
    }
    return std::make_shared<const CompactMesh>(CompactMesh::from_triangles(*tris));
}

std::shared_ptr<const CompactMesh> tessellate(const SurfaceFn& f, double u0, double u1, double v0, double v1,
                                              int nu, int nv, int material) {
    auto tris = std::make_shared<std::vector<Triangle>>();
    const double du = (u1 - u0) / nu, dv = (v1 - v0) / nv;
    const double hu = du * 1e-3, hv = dv * 1e-3;
    auto normal = [&](double u, double v) {
        // n = ∂F/∂u × ∂F/∂v by central differences.
        Vec3 fu = (f(u + hu, v) - f(u - hu, v)) / (2 * hu);
        Vec3 fv = (f(u, v + hv) - f(u, v - hv)) / (2 * hv);
        return normalize(cross(fu, fv));
    };
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const double us[2] = {u0 + i * du, u0 + (i + 1) * du};
            const double vs[2] = {v0 + j * dv, v0 + (j + 1) * dv};
            Vec3 p[2][2], n[2][2];
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b) {
                    p[a][b] = f(us[a], vs[b]);
                    n[a][b] = normal(us[a], vs[b]);
                }
            auto add = [&](int a0, int b0, int a1, int b1, int a2, int b2) {
                Triangle t{};
                t.p[0] = p[a0][b0]; t.p[1] = p[a1][b1]; t.p[2] = p[a2][b2];
                t.n[0] = n[a0][b0]; t.n[1] = n[a1][b1]; t.n[2] = n[a2][b2];
                const int ab[3][2] = {{a0, b0}, {a1, b1}, {a2, b2}};
                for (int k = 0; k < 3; ++k) {
                    t.uv[k][0] = (us[ab[k][0]] - u0) / (u1 - u0);
                    t.uv[k][1] = (vs[ab[k][1]] - v0) / (v1 - v0);
                }
                Vec3 area = cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
                if (!(dot(area, area) > 0)) return;  // collapsed at a pole
                // Normals where the derivative vanishes (poles) fall back to the face normal.
                for (Vec3& nn : t.n)
                    if (!(dot(nn, nn) > 0.5)) nn = normalize(area);
                t.has_normals = true;
                t.material = material;
                tris->push_back(t);
            };
            add(0, 0, 1, 0, 1, 1);
            add(0, 0, 1, 1, 0, 1);
        }
    }
    return std::make_shared<const CompactMesh>(CompactMesh::from_triangles(*tris));
}

}  // namespace imgtool::render
