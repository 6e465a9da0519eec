// Two-level acceleration (render/ray/intersect.cpp, MeshInstance): a mesh instanced under
// transforms — rotation, non-uniform scale, a mirror — renders as its flattened world-space copies
// do, and shares one object-space copy and one BVH between its instances.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "render/raster/scene_renderer.hpp"
#include "render/ray/intersect.hpp"
#include "render/ray/tracer.hpp"
#include "render/scene/scene_json.hpp"
#include "test_util.hpp"

namespace imgtool::render {
namespace {

std::string scene_text(bool smooth) {
    const std::string mesh = std::string(R"({"type": "mesh", "file": ")") + IMGTOOL_SOURCE_DIR +
                             "/data/meshes/bunny.obj\", \"smooth\": " + (smooth ? "true" : "false") +
                             R"(, "material": "bunny", "transform": [{"scale": 0.12}]})";
    return std::string(R"({
  "camera": {"eye": [0, 1.6, 4.2], "look_at": [0, 0.5, 0], "fov": 45, "width": 96, "height": 72},
  "background": [0.1, 0.1, 0.15],
  "materials": {
    "bunny": {"ka": [0.8, 0.6, 0.45], "kd": [0.8, 0.6, 0.45], "ks": 0.3, "shininess": 20},
    "glass": {"ka": 0.05, "kd": 0.05, "ks": 0.5, "kt": 0.9, "ior": 1.5},
    "floor": {"kd": 0.6, "kr": 0.3}
  },
  "lights": [{"type": "point", "position": [3, 5, 4], "intensity": 0.9}],
  "models": {"b": {"objects": [)") + mesh + R"(]}},
  "objects": [
    {"type": "plane", "normal": [0, 1, 0], "material": "floor"},
    {"type": "instance", "model": "b", "transform": [{"translate": [-1.2, 0, 0]}]},
    {"type": "instance", "model": "b", "transform": [{"scale": [1.6, 0.7, 1.1]}, {"rotate": {"axis": [0, 1, 0], "angle_deg": 35}}]},
    {"type": "instance", "model": "b", "transform": [{"scale": [-1, 1, 1]}, {"translate": [1.2, 0, 0.3]}]},
    {"type": "sphere", "center": [0.2, 0.35, 1.2], "radius": 0.3, "material": "glass"}
  ]
})";
}

Scene flatten(const SceneDesc& d, bool instances) {
    FlattenOptions o;
    o.instance_meshes = instances;
    auto s = scene_at_frame(d, 0, o);
    EXPECT_TRUE(s.ok()) << s.error().describe();
    return std::move(*s);
}

// A ray from a random point of the scene's box in a random direction (LCG `state`).
Ray random_ray(std::uint64_t& state) {
    auto rnd = [&] {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return double(state >> 11) * 0x1p-53;
    };
    Ray r;
    r.origin = {rnd() * 6 - 3, rnd() * 3, rnd() * 6 - 3};
    r.dir = normalize(Vec3{rnd() - 0.5, rnd() - 0.5, rnd() - 0.5});
    r.tmin = 1e-6;
    r.tmax = 10;
    return r;
}

TEST(Instancing, InstancedAndFlattenedRendersAgree) {
    for (bool smooth : {false, true}) {
        auto d = parse_scene(scene_text(smooth), "instances", ".");
        ASSERT_TRUE(d.ok()) << d.error().describe();
        const Scene flat = flatten(*d, false), inst = flatten(*d, true);
        ASSERT_EQ(flat.instances.size(), 0u);
        ASSERT_EQ(inst.instances.size(), 3u);
        ASSERT_EQ(inst.triangles.size(), 0u);
        ASSERT_GT(flat.triangles.size(), 3 * 1000u);
        // One mesh shared by the three instances.
        EXPECT_EQ(inst.instances[0].mesh.get(), inst.instances[2].mesh.get());
        EXPECT_LT(inst.instances[2].det_sign, 0);
        RenderOptions o;
        o.threads = 2;
        auto a = render(flat, o), b = render(inst, o);
        ASSERT_TRUE(a.ok() && b.ok());
        ASSERT_EQ(a->rgb.size(), b->rgb.size());
        double sq = 0, worst = 0;
        std::size_t differ = 0;
        for (std::size_t i = 0; i < a->rgb.size(); ++i) {
            const double e = std::abs(double(a->rgb[i]) - b->rgb[i]);
            sq += e * e;
            worst = std::max(worst, e);
            differ += e > 1e-6;
        }
        // The same rays hit the same triangles at the same t up to rounding (the ray, not the
        // triangle, is transformed): no sample may change which surface it sees.
        EXPECT_LT(std::sqrt(sq / a->rgb.size()), 1e-6) << "smooth " << smooth;
        EXPECT_LT(worst, 1e-4) << "smooth " << smooth << ", " << differ << " values differ by > 1e-6";
        EXPECT_EQ(a->stats.shadow_rays, b->stats.shadow_rays);
        EXPECT_EQ(a->stats.refraction_rays, b->stats.refraction_rays);
        // Memory: the instances hold one mesh copy instead of three.
        EXPECT_LT(b->memory.total(), a->memory.total() / 2);
    }
}

// Nearest and occlusion queries through instances against the flattened scene on random rays:
// same hit or miss, same t (1e-9 relative), normals facing the same way; occluded() agrees with
// nearest().
TEST(Instancing, QueriesAgreeWithTheFlattenedSceneOnRandomRays) {
    auto d = parse_scene(scene_text(true), "instances", ".");
    ASSERT_TRUE(d.ok());
    const Scene flat = flatten(*d, false), inst = flatten(*d, true);
    const SceneIntersector wf(flat, AccelKind::bvh), wi(inst, AccelKind::bvh);
    std::uint64_t state = 7;
    int hits = 0;
    for (int i = 0; i < 4000; ++i) {
        const Ray r = random_ray(state);
        Stats s;
        Hit hf, hi;
        const bool a = wf.nearest(r, hf, s), b = wi.nearest(r, hi, s);
        ASSERT_EQ(a, b) << i;
        EXPECT_EQ(wi.occluded(r, s), b) << i;
        if (!a) continue;
        ++hits;
        EXPECT_NEAR(hf.t, hi.t, 1e-9 * std::max(1.0, hf.t)) << i;
        EXPECT_GT(dot(hf.geometric_normal, hi.geometric_normal), 1 - 1e-9) << i;
        EXPECT_GT(dot(hf.normal, hi.normal), 1 - 1e-9) << i;
        EXPECT_EQ(hf.front_face, hi.front_face) << i;
    }
    EXPECT_GT(hits, 500);
}

// The instanced meshes' 4-wide BVH traversed by the SSE slab test and by its scalar twin
// (Bvh4::slab4_scalar, use_wide_bvh(false)): the same hits, bit for bit, and the same count of
// node visits and triangle tests (the scene's top level, whose portable path is the binary
// BVH, is a single leaf of four primitives here, one visit either way).
TEST(Instancing, ScalarAndSseTraversalOfAMeshBvhFindIdenticalHits) {
    auto d = parse_scene(scene_text(true), "instances", ".");
    ASSERT_TRUE(d.ok());
    const Scene inst = flatten(*d, true);
    SceneIntersector sse(inst, AccelKind::bvh), scalar(inst, AccelKind::bvh);
    scalar.use_wide_bvh(false);
    std::uint64_t state = 11;
    int hits = 0;
    Stats sa, sb;
    for (int i = 0; i < 4000; ++i) {
        const Ray r = random_ray(state);
        Hit ha, hb;
        const bool a = sse.nearest(r, ha, sa), b = scalar.nearest(r, hb, sb);
        ASSERT_EQ(a, b) << i;
        EXPECT_EQ(sse.occluded(r, sa), scalar.occluded(r, sb)) << i;
        if (!a) continue;
        hits += ha.prim >> 28 == std::uint32_t(PrimKind::instance);
        EXPECT_EQ(ha.t, hb.t) << i;
        EXPECT_EQ(ha.slot, hb.slot) << i;
        EXPECT_EQ(ha.prim, hb.prim) << i;
    }
    EXPECT_GT(hits, 150);  // rays that hit a bunny (205 of 4000)
    EXPECT_EQ(sa.node_visits, sb.node_visits);
    EXPECT_EQ(sa.intersection_tests, sb.intersection_tests);
}

// MeshInstance::similarity: rotations, mirrors and uniform scales are similarities (their
// shading normals take one transform), a non-uniform scale is not.
TEST(Instancing, SimilarityTransformsAreRecognised) {
    auto d = parse_scene(scene_text(true), "instances", ".");
    ASSERT_TRUE(d.ok());
    const Scene inst = flatten(*d, true);
    ASSERT_EQ(inst.instances.size(), 3u);
    EXPECT_TRUE(inst.instances[0].similarity);   // translate · scale 0.12
    EXPECT_FALSE(inst.instances[1].similarity);  // scale [1.6, 0.7, 1.1] · rotate
    EXPECT_TRUE(inst.instances[2].similarity);   // mirror · translate
    const auto mesh = inst.instances[0].mesh;
    const Aabb box = mesh_bounds(*mesh);
    EXPECT_TRUE(make_instance(mesh, Mat4::rotate({1, 2, 3}, 0.7) * Mat4::scale(Vec3{2.5}), box).similarity);
    EXPECT_FALSE(make_instance(mesh, Mat4::scale({1, 1, 1.001}), box).similarity);
}

// An instanced mesh is stored once, compactly (render/scene/compact_mesh.hpp): its storage and
// its BVH take at most 100 bytes a triangle (issue 19's target; the bunny: about 84).
TEST(Instancing, AMeshWithItsBvhTakesAtMost100BytesATriangle) {
    auto d = parse_scene(scene_text(true), "instances", ".");
    ASSERT_TRUE(d.ok());
    const Scene inst = flatten(*d, true);
    const SceneIntersector w(inst, AccelKind::bvh);
    const auto m = w.memory();
    EXPECT_EQ(m.mesh_triangles, inst.instances[0].mesh->size());  // counted once for 3 instances
    EXPECT_GT(m.per_mesh_triangle(), 40.0);  // at least the leaf vertices: the count is real
    EXPECT_LE(m.per_mesh_triangle(), 100.0);
}

// The rasterizer draws world-space triangles: given a scene with instances it copies them out,
// and draws exactly what it draws from the flattened scene.
TEST(Instancing, TheRasterizerDrawsInstancedScenesAsFlattenedOnes) {
    auto d = parse_scene(scene_text(true), "instances", ".");
    ASSERT_TRUE(d.ok());
    const Scene flat = flatten(*d, false), inst = flatten(*d, true);
    raster::SceneRasterOptions o;
    o.width = 64;
    o.height = 48;
    o.threads = 1;
    auto a = raster::render_scene_raster(flat, o), b = raster::render_scene_raster(inst, o);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(a->rgb == b->rgb);
    const Scene copied = without_instances(inst);
    EXPECT_EQ(copied.triangles.size(), flat.triangles.size());
    EXPECT_TRUE(copied.instances.empty());
}

}  // namespace
}  // namespace imgtool::render
