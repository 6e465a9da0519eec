// Scene queries: dispatch per primitive kind, acceleration structure, and completion of the
// nearest hit (point, normals turned towards the ray, texture coordinates).
#include "render/ray/intersect.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "render/ray/octree.hpp"
#include "render/ray/shapes.hpp"
#include "render/ray/triangle_test.hpp"
#include "render/scene/texture.hpp"

namespace imgtool::render {

const char* to_string(AccelKind k) {
    switch (k) {
        case AccelKind::none: return "none";
        case AccelKind::bvh: return "bvh";
        case AccelKind::octree: return "octree";
    }
    return "?";
}

Aabb bounds_of(const Scene& s, PrimRef p) {
    Aabb b;
    switch (p.kind) {
        case PrimKind::sphere: {
            const Sphere& sp = s.spheres[p.index];
            b.extend(sp.center - Vec3(sp.radius));
            b.extend(sp.center + Vec3(sp.radius));
            return b;
        }
        case PrimKind::box: return s.boxes[p.index].box;
        case PrimKind::quadric: return s.quadrics[p.index].clip;
        case PrimKind::polygon: return s.polygons[p.index].bounds;
        case PrimKind::triangle:
            for (const Vec3& v : s.triangles[p.index].p) b.extend(v);
            return b;
        case PrimKind::plane: return Aabb{Vec3(-INFINITY), Vec3(INFINITY)};
        case PrimKind::instance: return s.instances[p.index].bounds;
    }
    return b;
}

SceneIntersector::Memory SceneIntersector::memory() const {
    Memory m;
    m.triangle_records = scene_.triangles.capacity() * sizeof(Triangle);
    m.leaf_triangles = slots_.capacity() * sizeof(SlotTriangle);
    m.prim_refs = (bounded_.capacity() + unbounded_.capacity() + bvh_.prims().capacity()) * sizeof(PrimRef);
    m.bvh_nodes = bvh_.nodes().capacity() * sizeof(BvhNode);
    m.bvh4_nodes = bvh4_.bytes();
    for (const MeshAccel& a : meshes_) {
        m.mesh_storage += a.mesh->bytes();
        m.mesh_accel += a.packs.capacity() * sizeof(TrianglePack) + a.bvh4.bytes() + sizeof(MeshAccel);
        m.mesh_triangles += a.mesh->size();
    }
    m.instance_records = scene_.instances.capacity() * sizeof(MeshInstance) + instance_mesh_.capacity() * sizeof(std::uint32_t);
    return m;
}

SceneIntersector::SceneIntersector(const Scene& scene, AccelKind accel, int threads)
    : scene_(scene), accel_(accel) {
    std::vector<Aabb> boxes;
    auto add = [&](PrimKind k, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            PrimRef r{k, std::uint32_t(i)};
            Aabb b = bounds_of(scene, r);
            if (b.finite()) {
                bounded_.push_back(r);
                boxes.push_back(b);
            } else {
                unbounded_.push_back(r);
            }
        }
    };
    add(PrimKind::sphere, scene.spheres.size());
    add(PrimKind::box, scene.boxes.size());
    add(PrimKind::quadric, scene.quadrics.size());
    add(PrimKind::polygon, scene.polygons.size());
    add(PrimKind::triangle, scene.triangles.size());
    add(PrimKind::plane, scene.planes.size());
    add(PrimKind::instance, scene.instances.size());
    // One object-space BVH per distinct mesh (instances share it).
    std::vector<const CompactMesh*> distinct;
    for (const MeshInstance& in : scene.instances) {
        const CompactMesh* mesh = in.mesh.get();
        auto it = std::find(distinct.begin(), distinct.end(), mesh);
        if (it == distinct.end()) {
            distinct.push_back(mesh);
            MeshAccel& a = meshes_.emplace_back();
            a.mesh = mesh;
            {
                std::vector<PrimRef> prims(mesh->size());
                std::vector<Aabb> tri_boxes(mesh->size());
                for (std::size_t i = 0; i < mesh->size(); ++i) {
                    prims[i] = {PrimKind::triangle, std::uint32_t(i)};
                    for (std::uint32_t v : mesh->faces[i]) tri_boxes[i].extend(mesh->position(v));
                }
                Bvh binary;  // dropped at the end of this block
                BvhOptions bo;
                bo.leaf_block = TrianglePack::kLanes;
                bo.threads = threads;
                binary.build(std::move(prims), tri_boxes, bo);
                a.bvh4.build(binary, false);
                // Each leaf's triangles into ⌈count/4⌉ packs, in node order; padding lanes
                // repeat the leaf's last triangle (masked out by the count).
                a.bvh4.for_each_leaf([&](std::uint32_t& child, std::uint32_t count) {
                    const std::uint32_t first = child;
                    child = std::uint32_t(a.packs.size());
                    for (std::uint32_t b = 0; b < count; b += TrianglePack::kLanes) {
                        TrianglePack& pk = a.packs.emplace_back();
                        for (int l = 0; l < TrianglePack::kLanes; ++l) {
                            const std::uint32_t f = binary.prims()[first + std::min(b + std::uint32_t(l), count - 1)].index;
                            pk.face[l] = f;
                            for (int k = 0; k < 3; ++k)
                                for (int c = 0; c < 3; ++c)
                                    pk.p[k][c][l] = mesh->positions[mesh->faces[f][std::size_t(k)]][std::size_t(c)];
                        }
                    }
                });
                a.packs.shrink_to_fit();
            }
            it = distinct.end() - 1;
        }
        instance_mesh_.push_back(std::uint32_t(it - distinct.begin()));
    }
    if (accel_ == AccelKind::bvh) {
        BvhOptions bo;
        bo.threads = threads;
        bvh_.build(bounded_, boxes, bo);
        bvh4_.build(bvh_);
        slots_.resize(bvh_.prims().size());
        for (std::size_t i = 0; i < bvh_.prims().size(); ++i) {
            const PrimRef r = bvh_.prims()[i];
            if (r.kind == PrimKind::triangle) {
                const Triangle& t = scene.triangles[r.index];
                slots_[i] = {{t.p[0], t.p[1], t.p[2]}, r.index | (t.has_normals ? kSmooth : 0u), t.material};
            }
        }
    }
    if (accel_ == AccelKind::octree) octree_ = std::make_unique<Octree>(bounded_, boxes);
    for (const Material& m : scene.materials)
        if (m.alpha_test && m.texture >= 0 && scene.textures[std::size_t(m.texture)].kind == TextureKind::image)
            alpha_cut_ = true;
}

bool SceneIntersector::cut(const Hit& hit) const {
    const Material& m = scene_.materials[std::size_t(hit.material)];
    if (!m.alpha_test || m.texture < 0) return false;
    const Texture& t = scene_.textures[std::size_t(m.texture)];
    if (t.kind != TextureKind::image) return false;
    // The alpha test of the rasterizer (GEQUAL 0.5, OpenGL 2.1 §4.1.4), on the texel the
    // shader would read (render/ray/shade.cpp samples at the same point and uv).
    return sample_texture_rgba(t, hit.point, hit.u, hit.v).w < 0.5;
}

// Alpha-tested scenes: the nearest hit, skipping cut hits by shooting the same ray again from
// just beyond each one (tmin = t; every shape's test needs t > tmin and computes t the same way
// for the same ray, so the cut surface is not found again). Each round passes at least one more
// surface; after kMaxCuts cut surfaces along one ray the next hit counts whatever its alpha (a
// bound on the work, far beyond any forest).
constexpr int kMaxCuts = 1024;

bool SceneIntersector::nearest(const Ray& ray, Hit& hit, Stats& stats) const {
    if (!alpha_cut_) return nearest_first(ray, hit, stats);
    Ray r = ray;
    for (int i = 0;; ++i) {
        hit = Hit{};
        if (!nearest_first(r, hit, stats)) return false;
        if (i == kMaxCuts || !cut(hit)) return true;
        r.tmin = hit.t;
    }
}

bool SceneIntersector::occluded(const Ray& ray, Stats& stats) const {
    if (!alpha_cut_) return occluded_any(ray, stats);
    // Any-hit traversal stops at the first (not the nearest) hit, so an opaque hit behind a cut
    // one could be missed; walk the hits front to back instead.
    Ray r = ray;
    Hit h;
    for (int i = 0;; ++i) {
        h = Hit{};
        if (!nearest_first(r, h, stats)) return false;
        if (i == kMaxCuts || !cut(h)) return true;
        r.tmin = h.t;
    }
}

SceneIntersector::~SceneIntersector() = default;

// The texture coordinates at the hit's barycentric weights (u of p[1], v of p[2]), replacing
// them; 0 for untextured materials (not needed).
void SceneIntersector::triangle_uv(const Triangle& t, Hit& hit) const {
    if (scene_.materials[std::size_t(hit.material)].texture < 0) {
        hit.u = hit.v = 0;
        return;
    }
    const double w0 = 1 - hit.u - hit.v;
    const double u = w0 * t.uv[0][0] + hit.u * t.uv[1][0] + hit.v * t.uv[2][0];
    const double v = w0 * t.uv[0][1] + hit.u * t.uv[1][1] + hit.v * t.uv[2][1];
    hit.u = u;
    hit.v = v;
}

// The flattened triangle's normals, from the object-space one: the geometric normal of the
// transformed vertices is det(M)·M⁻ᵀ·n (cross(Ma, Mb) = det(M)·M⁻ᵀ(a × b)), so the sign of the
// determinant keeps the winding (front face) of a mirrored instance; vertex normals are
// transformed by M⁻ᵀ and normalized before the interpolation, as scene_at_frame does for a
// flattened mesh.
void SceneIntersector::finish_instance(std::uint32_t index, Hit& hit, Vec3& shading) const {
    const MeshInstance& in = scene_.instances[index];
    const MeshAccel& a = meshes_[instance_mesh_[index]];
    const CompactMesh& mesh = *a.mesh;
    const TrianglePack& pk = a.packs[hit.slot / TrianglePack::kLanes];
    const int l = int(hit.slot % TrianglePack::kLanes);
    const Vec3 p[3] = {{pk.p[0][0][l], pk.p[0][1][l], pk.p[0][2][l]},
                       {pk.p[1][0][l], pk.p[1][1][l], pk.p[1][2][l]},
                       {pk.p[2][0][l], pk.p[2][1][l], pk.p[2][2][l]}};
    const auto& face = mesh.faces[pk.face[l]];
    hit.material = mesh.material;
    const double w0 = 1 - hit.u - hit.v;
    hit.geometric_normal = normalize(in.normal_to_world.vector(cross(p[1] - p[0], p[2] - p[0])) * in.det_sign);
    if (mesh.smooth() && in.similarity) {
        // One transform of the interpolated normal (MeshInstance::similarity: the same direction).
        const Vec3 n = w0 * mesh.normal(face[0]) + hit.u * mesh.normal(face[1]) + hit.v * mesh.normal(face[2]);
        shading = normalize(in.normal_to_world.vector(n));
    } else if (mesh.smooth()) {
        Vec3 n[3];
        for (int k = 0; k < 3; ++k) n[k] = normalize(in.normal_to_world.vector(mesh.normal(face[std::size_t(k)])));
        shading = normalize(w0 * n[0] + hit.u * n[1] + hit.v * n[2]);
    } else {
        shading = hit.geometric_normal;
    }
    if (scene_.materials[std::size_t(hit.material)].texture < 0 || mesh.uvs.empty()) {
        hit.u = hit.v = 0;
    } else {
        const auto& t0 = mesh.uvs[face[0]];
        const auto& t1 = mesh.uvs[face[1]];
        const auto& t2 = mesh.uvs[face[2]];
        const double u = w0 * double(t0[0]) + hit.u * double(t1[0]) + hit.v * double(t2[0]);
        const double v = w0 * double(t0[1]) + hit.u * double(t1[1]) + hit.v * double(t2[1]);
        hit.u = u;
        hit.v = v;
    }
}

bool SceneIntersector::test_instance(std::uint32_t index, const Ray& ray, double& best, Hit& hit, bool any,
                                     Stats& stats) const {
    const MeshInstance& in = scene_.instances[index];
    const MeshAccel& a = meshes_[instance_mesh_[index]];
    // The affine map keeps the ray parameter: M⁻¹(o + t·d) = M⁻¹o + t·(M⁻¹d).
    Ray r = ray;
    r.origin = in.to_object.point(ray.origin);
    r.dir = in.to_object.vector(ray.dir);
    r.tmax = best;
    const RayPre pre(r);
    Hit h;
    std::uint32_t found_slot = 0;
    auto leaf = [&](std::uint32_t first_pack, std::uint32_t count) {
        const std::uint32_t s = mesh_leaf(a, first_pack, count, r, pre, best, h, any, stats);
        if (s == kNoSlot) return false;
        found_slot = s;
        return true;
    };
    const bool found = wide_ ? a.bvh4.traverse_leaves(pre, best, any, stats, leaf)
                             : a.bvh4.traverse_leaves<true>(pre, best, any, stats, leaf);
    if (!found) return false;
    hit.t = h.t;
    hit.u = h.u;
    hit.v = h.v;
    hit.slot = found_slot;
    hit.material = a.mesh->material;
    return true;
}

std::uint32_t SceneIntersector::mesh_leaf(const MeshAccel& a, std::uint32_t first_pack, std::uint32_t count,
                                          const Ray& r, const RayPre& pre, double& best, Hit& h, bool any,
                                          Stats& stats) const {
    // The leaf's packs of four triangles, in AVX2 lanes or one triangle after another.
    const bool simd = wide_ && pack_simd_available();
    std::uint32_t found = kNoSlot;
    for (std::uint32_t b = 0; count > 0; ++b) {
        const int lanes = int(std::min<std::uint32_t>(count, TrianglePack::kLanes));
        count -= std::uint32_t(lanes);
        stats.intersection_tests += std::uint64_t(lanes);
        const TrianglePack& pk = a.packs[first_pack + b];
        const int l = simd ? intersect_pack_avx2(pk, lanes, r, pre, best, h) : intersect_pack_scalar(pk, lanes, r, pre, best, h);
        if (l < 0) continue;
        found = (first_pack + b) * TrianglePack::kLanes + std::uint32_t(l);
        if (any) break;
    }
    return found;
}

bool SceneIntersector::test(PrimRef p, const Ray& ray, const RayPre& pre, double& best,
                            Hit& hit, bool any, Stats& stats) const {
    bool h = false;
    switch (p.kind) {
        case PrimKind::instance: h = test_instance(p.index, ray, best, hit, any, stats); break;
        case PrimKind::sphere: h = intersect(scene_.spheres[p.index], ray, best, hit); break;
        case PrimKind::box: h = intersect(scene_.boxes[p.index], ray, pre, best, hit); break;
        case PrimKind::quadric: h = intersect(scene_.quadrics[p.index], ray, best, hit); break;
        case PrimKind::polygon: h = intersect(scene_.polygons[p.index], ray, best, hit); break;
        case PrimKind::triangle: h = intersect(scene_.triangles[p.index], ray, pre, best, hit); break;
        case PrimKind::plane: h = intersect(scene_.planes[p.index], ray, best, hit); break;
    }
    if (h) hit.prim = (std::uint32_t(p.kind) << 28) | p.index;
    return h;
}

bool SceneIntersector::test_slot(std::uint32_t slot, const Ray& ray, const RayPre& pre, double& best,
                                 Hit& hit, bool any, Stats& stats) const {
    const SlotTriangle& s = slots_[slot];
    if (s.index & kNotTriangle) return test(bvh_.prims()[slot], ray, pre, best, hit, any, stats);
    if (!intersect_triangle(s.p, ray, pre, best, hit)) return false;
    hit.prim = (std::uint32_t(PrimKind::triangle) << 28) | (s.index & kIndexMask);
    hit.material = s.material;
    hit.slot = slot;
    if (s.index & kSmooth) {
        // finish() will read the vertex normals: start loading them while traversal goes on.
        const char* n = reinterpret_cast<const char*>(scene_.triangles[s.index & kIndexMask].n);
        __builtin_prefetch(n);
        __builtin_prefetch(n + sizeof(Vec3) * 3 - 1);
    }
    return true;
}

bool SceneIntersector::nearest_first(const Ray& ray, Hit& hit, Stats& stats) const {
    RayPre pre(ray);
    double best = ray.tmax;
    bool found = false;
    auto one = [&](PrimRef p) {
        ++stats.intersection_tests;
        return test(p, ray, pre, best, hit, false, stats);
    };
    auto slot = [&](std::uint32_t s) {
        ++stats.intersection_tests;
        return test_slot(s, ray, pre, best, hit, false, stats);
    };
    for (PrimRef p : unbounded_) found |= one(p);
    switch (accel_) {
        case AccelKind::none:
            for (PrimRef p : bounded_) found |= one(p);
            break;
        case AccelKind::bvh:
            found |= wide_ ? bvh4_.traverse(pre, best, false, stats, slot)
                           : bvh_.traverse(ray, pre, best, false, stats, slot);
            break;
        case AccelKind::octree: found |= octree_->traverse(ray, pre, best, false, stats, one); break;
    }
    if (found) finish(ray, hit);
    return found;
}

bool SceneIntersector::occluded(const Ray& ray, Stats& stats, Occluder& cache) const {
    if (alpha_cut_ || accel_ != AccelKind::bvh) return occluded(ray, stats);
    return occluded_any(ray, stats, &cache);
}

bool SceneIntersector::cached_blocks(const Ray& ray, const RayPre& pre, const Occluder& c, Stats& stats) const {
    double best = ray.tmax;
    Hit scratch;
    ++stats.intersection_tests;
    const PrimRef p = bvh_.prims()[c.slot];
    if (p.kind != PrimKind::instance || c.pack == Occluder::kNone)
        return test_slot(c.slot, ray, pre, best, scratch, true, stats);
    // One pack of the instance (its padding lanes repeat a real triangle, so all four count).
    const MeshInstance& in = scene_.instances[p.index];
    const MeshAccel& a = meshes_[instance_mesh_[p.index]];
    Ray r = ray;
    r.origin = in.to_object.point(ray.origin);
    r.dir = in.to_object.vector(ray.dir);
    const RayPre po(r);
    stats.intersection_tests += TrianglePack::kLanes;
    const TrianglePack& pk = a.packs[c.pack];
    return (wide_ && pack_simd_available() ? intersect_pack_avx2(pk, TrianglePack::kLanes, r, po, best, scratch)
                                           : intersect_pack_scalar(pk, TrianglePack::kLanes, r, po, best, scratch)) >= 0;
}

bool SceneIntersector::occluded_any(const Ray& ray, Stats& stats, Occluder* cache) const {
    RayPre pre(ray);
    double best = ray.tmax;
    Hit scratch;
    auto one = [&](PrimRef p) {
        ++stats.intersection_tests;
        return test(p, ray, pre, best, scratch, true, stats);
    };
    if (cache && cache->slot != Occluder::kNone && cached_blocks(ray, pre, *cache, stats)) return true;
    auto slot = [&](std::uint32_t s) {
        ++stats.intersection_tests;
        if (!test_slot(s, ray, pre, best, scratch, true, stats)) return false;
        if (cache) {
            cache->slot = s;
            // An instance's hit names its pack (hit.slot = 4·pack + lane, see test_instance).
            cache->pack = bvh_.prims()[s].kind == PrimKind::instance ? scratch.slot / TrianglePack::kLanes
                                                                     : Occluder::kNone;
        }
        return true;
    };
    for (PrimRef p : unbounded_)
        if (one(p)) return true;
    switch (accel_) {
        case AccelKind::none:
            for (PrimRef p : bounded_)
                if (one(p)) return true;
            return false;
        case AccelKind::bvh:
            return wide_ ? bvh4_.traverse(pre, best, true, stats, slot)
                         : bvh_.traverse(ray, pre, best, true, stats, slot);
        case AccelKind::octree: return octree_->traverse(ray, pre, best, true, stats, one);
    }
    return false;
}

void SceneIntersector::finish(const Ray& ray, Hit& hit) const {
    const PrimKind kind = PrimKind(hit.prim >> 28);
    const std::uint32_t index = hit.prim & 0x0fffffffu;
    hit.point = ray.at(hit.t);
    Vec3 shading;
    switch (kind) {
        case PrimKind::triangle: {
            const Triangle& t = scene_.triangles[index];
            // The slot (in cache from the test) has the vertices, the material and the
            // smooth flag; the Triangle record is read only for what is needed.
            const SlotTriangle* s = hit.slot < slots_.size() && (slots_[hit.slot].index & kIndexMask) == index &&
                                            !(slots_[hit.slot].index & kNotTriangle)
                                        ? &slots_[hit.slot]
                                        : nullptr;
            const Vec3* p = s ? s->p : t.p;
            hit.material = s ? s->material : t.material;
            const bool smooth = s ? (s->index & kSmooth) != 0 : t.has_normals;
            const double w0 = 1 - hit.u - hit.v;
            hit.geometric_normal = normalize(cross(p[1] - p[0], p[2] - p[0]));
            shading = smooth ? normalize(w0 * t.n[0] + hit.u * t.n[1] + hit.v * t.n[2]) : hit.geometric_normal;
            triangle_uv(t, hit);
            break;
        }
        case PrimKind::instance: finish_instance(index, hit, shading); break;
        case PrimKind::sphere: {
            // Longitude/latitude parameters.
            const Sphere& s = scene_.spheres[index];
            Vec3 d = (hit.point - s.center) / s.radius;
            hit.u = 0.5 + std::atan2(d.z, d.x) / (2 * std::numbers::pi);
            hit.v = 0.5 + std::asin(std::clamp(d.y, -1.0, 1.0)) / std::numbers::pi;
            shading = hit.geometric_normal;
            break;
        }
        case PrimKind::plane: {
            // Coordinates along two axes spanning the plane.
            const Plane& p = scene_.planes[index];
            Vec3 a = std::abs(p.normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
            Vec3 e1 = normalize(cross(p.normal, a)), e2 = cross(p.normal, e1);
            Vec3 d = hit.point - p.point;
            hit.u = dot(d, e1);
            hit.v = dot(d, e2);
            shading = hit.geometric_normal;
            break;
        }
        default:
            hit.u = hit.point.x;
            hit.v = hit.point.z;
            shading = hit.geometric_normal;
            break;
    }
    // Turn the normals towards the incoming ray; remember which side was hit (for refraction).
    hit.front_face = dot(hit.geometric_normal, ray.dir) < 0;
    if (!hit.front_face) {
        hit.geometric_normal = -hit.geometric_normal;
        shading = -shading;
    }
    // A shading normal pointing away from the viewer (interpolated normals on silhouettes)
    // is bent back to the geometric one.
    if (dot(shading, ray.dir) > 0) shading = hit.geometric_normal;
    hit.normal = shading;
}

}  // namespace imgtool::render
