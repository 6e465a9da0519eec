// Nearest-hit and occlusion queries over a whole scene: unbounded primitives (planes,
// unclipped quadrics) are tested directly, bounded ones through the acceleration structure
// (a BVH, an octree, or a plain list when the scene has only a handful of objects).
#pragma once

#include <array>
#include <memory>

#include "render/ray/bvh.hpp"
#include "render/ray/bvh4.hpp"
#include "render/ray/triangle_pack.hpp"
#include "render/scene/compact_mesh.hpp"
#include "render/scene/ray.hpp"
#include "render/scene/scene.hpp"
#include "render/ray/stats.hpp"

namespace imgtool::render {

class Octree;

enum class AccelKind { none, bvh, octree };
const char* to_string(AccelKind k);

class SceneIntersector {
public:
    // `threads`: of the BVH builds (≤ 0: all cores; the trees are the same for any count).
    SceneIntersector(const Scene& scene, AccelKind accel, int threads = 0);
    ~SceneIntersector();
    AccelKind accel() const { return accel_; }
    std::size_t bounded_count() const { return bounded_.size(); }
    std::size_t unbounded_count() const { return unbounded_.size(); }
    const Bvh& bvh() const { return bvh_; }
    const Bvh4& bvh4() const { return bvh4_; }
    // Bytes held for the scene's triangles and the acceleration structures (capacity of each
    // array): the scene's Triangle records, the leaf-order copies traversal reads, the
    // primitive references and the two BVHs. Per triangle when the scene is all triangles.
    struct Memory {
        std::size_t triangle_records = 0, leaf_triangles = 0, prim_refs = 0, bvh_nodes = 0, bvh4_nodes = 0;
        // Instanced meshes: their storage (render/scene/compact_mesh.hpp, once per mesh), their
        // leaf-order float vertices and 4-wide BVHs; the mesh triangles; the instance records.
        std::size_t mesh_storage = 0, mesh_accel = 0, mesh_triangles = 0, instance_records = 0;
        std::size_t total() const {
            return triangle_records + leaf_triangles + prim_refs + bvh_nodes + bvh4_nodes + mesh_storage +
                   mesh_accel + instance_records;
        }
        // Bytes per triangle of the instanced meshes (storage and acceleration), 0 without.
        double per_mesh_triangle() const {
            return mesh_triangles == 0 ? 0.0 : double(mesh_storage + mesh_accel) / double(mesh_triangles);
        }
    };
    Memory memory() const;
    // Single rays traverse the 4-wide SSE BVH (default) or the binary one with the scalar
    // slab test (the portable reference path, kept for tests and the bench).
    // Instanced meshes: also their leaves, four triangles at once in AVX2 (when the CPU has it)
    // or one after another.
    void use_wide_bvh(bool on) { wide_ = on; }

    // Nearest hit in (ray.tmin, ray.tmax); fills point, normals (facing the ray), uv. A hit on
    // an alpha-tested material (Material::alpha_test) where the texture's alpha is < 0.5 does not
    // count: the query goes on from just beyond it (tmin = its t).
    bool nearest(const Ray& ray, Hit& hit, Stats& stats) const;
    // True when anything lies in (ray.tmin, ray.tmax) — shadow rays; alpha-cut hits do not
    // occlude (so an alpha-tested billboard casts a shadow of its texture's shape).
    bool occluded(const Ray& ray, Stats& stats) const;
    // Shadow cache (Haines & Greenberg 1986, "The Light Buffer": the last object that blocked a
    // light is the likeliest blocker of the next shadow ray towards it): the occluder found by
    // the last query that used this entry — a BVH leaf slot and, for an instance, the pack of
    // four triangles that blocked — is tested first; on a miss the full query runs and the entry
    // takes its occluder. The answer is the same as occluded()'s; only the work differs.
    // Applies to the BVH without alpha-tested materials (else the plain query runs).
    struct Occluder {
        static constexpr std::uint32_t kNone = 0xffffffffu;
        std::uint32_t slot = kNone;  // BVH leaf position of the occluding primitive
        std::uint32_t pack = kNone;  // an instance's occluding pack
    };
    bool occluded(const Ray& ray, Stats& stats, Occluder& cache) const;
    // Whether the scene has alpha-tested image-textured materials (then packets are not used).
    bool alpha_tested() const { return alpha_cut_; }
    // Nearest hits of n ≤ kPacketMax rays at once (render/ray/intersect_packet.cpp): traced as one
    // packet through the BVH when they are coherent (render/ray/packet.hpp), else one by one.
    // Bit i of the result is set when rays[i] hit; hits[i] is then filled as by nearest().
    std::uint64_t nearest_packet(const Ray* rays, int n, Hit* hits, Stats& stats) const;
    // Occlusion of n ≤ kPacketMax rays at once (any hit, each ray stops at its first): bit i set
    // when something lies on rays[i] in (tmin, tmax), as occluded() says. Rays with a common
    // origin and tmin (shadow rays from a point light) go as one packet; others one by one.
    std::uint64_t occluded_packet(const Ray* rays, int n, Stats& stats) const;

private:
    bool nearest_first(const Ray& ray, Hit& hit, Stats& stats) const;
    bool occluded_any(const Ray& ray, Stats& stats, Occluder* cache = nullptr) const;
    // The cached occluder alone: true when it blocks the ray.
    bool cached_blocks(const Ray& ray, const RayPre& pre, const Occluder& c, Stats& stats) const;
    bool cut(const Hit& hit) const;  // a finished hit on a transparent texel of an alpha-tested material
    bool alpha_cut_ = false;
    // `any`: an occlusion query (an instance's own BVH may stop at its first hit).
    // `stats`: where an instance's inner traversal counts its node visits and triangle tests.
    bool test(PrimRef p, const Ray& ray, const RayPre& pre, double& best, Hit& hit, bool any, Stats& stats) const;
    // An instance: the ray moved into the mesh's space (same t), its BVH traversed.
    bool test_instance(std::uint32_t index, const Ray& ray, double& best, Hit& hit, bool any, Stats& stats) const;
    void finish_instance(std::uint32_t index, Hit& hit, Vec3& shading) const;
    // Instances the rays of a packet reached, each traced afterwards as a packet in its own space.
    std::uint64_t instance_packets(const Ray* rays, const std::uint32_t* slots, const std::uint64_t* masks,
                                   int count, RayPacket& pk, Hit* hits, Stats& stats) const;
    void triangle_uv(const Triangle& t, Hit& hit) const;
    void finish(const Ray& ray, Hit& hit) const;
    const Scene& scene_;
    AccelKind accel_;
    // Tests the primitive at BVH leaf position `slot`.
    bool test_slot(std::uint32_t slot, const Ray& ray, const RayPre& pre, double& best, Hit& hit,
                   bool any, Stats& stats) const;
    std::vector<PrimRef> bounded_, unbounded_;
    Bvh bvh_;
    Bvh4 bvh4_;
    bool wide_ = true;
    // Triangle vertices in BVH leaf order (80 bytes per triangle, contiguous per leaf), so
    // traversal touches only what the test needs: neither the PrimRef nor the (200-byte)
    // Triangle record. finish() takes the geometric normal and material from here too and
    // reads the Triangle only for vertex normals (smooth meshes) and texture coordinates
    // (textured materials).
    static constexpr std::uint32_t kNotTriangle = 1u << 31, kSmooth = 1u << 30, kIndexMask = kSmooth - 1;
    struct SlotTriangle {
        Vec3 p[3];
        std::uint32_t index = kNotTriangle;  // triangle index | kSmooth, or kNotTriangle
        std::int32_t material = 0;
    };
    std::vector<SlotTriangle, AlignedAllocator<SlotTriangle, 64>> slots_;
    std::unique_ptr<Octree> octree_;
    // Two-level acceleration: one BVH per distinct mesh of the scene's instances (built once,
    // shared by every instance of it), in object space; the instances themselves are bounded
    // primitives of the scene's BVH (the top level). A mesh keeps only the 4-wide BVH (its
    // binary tree is dropped after the collapse; Bvh4's scalar traversal is the portable path)
    // and its leaves' triangles as float vertices in packs of four (render/ray/triangle_pack.hpp:
    // 160 bytes a pack, built with the SAH in blocks of four so that leaves are full), widened to
    // double for the watertight test exactly as the flattened copies are. A leaf slot's child is
    // the index of its first pack, its count the number of triangles; hit.slot = 4·pack + lane.
    struct MeshAccel {
        const CompactMesh* mesh = nullptr;
        Bvh4 bvh4;
        std::vector<TrianglePack, AlignedAllocator<TrianglePack, 64>> packs;
    };
    std::vector<MeshAccel> meshes_;
    // Tests the packs from `first_pack` holding `count` triangles of mesh `a` for ray r (in the
    // mesh's space); the hit's slot (4·pack + lane, lowering best, filling h) or kNoSlot.
    static constexpr std::uint32_t kNoSlot = 0xffffffffu;
    std::uint32_t mesh_leaf(const MeshAccel& a, std::uint32_t first_pack, std::uint32_t count, const Ray& r,
                            const RayPre& pre, double& best, Hit& h, bool any, Stats& stats) const;
    std::vector<std::uint32_t> instance_mesh_;  // scene instance -> meshes_ index
};

// World-space bounds of a primitive (infinite for unbounded ones).
Aabb bounds_of(const Scene& scene, PrimRef p);

}  // namespace imgtool::render
