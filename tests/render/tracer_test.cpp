// The tracer as a whole: identical output for any thread count, the statistics of the skip
// rules, the same picture at every scene scale, acceleration structures that change the work
// but not the image, and the anti-aliasing modes.
#include <gtest/gtest.h>

#include <cmath>

#include "render/scene/scene_json.hpp"
#include "render/ray/adaptive.hpp"
#include "render/ray/tracer.hpp"
#include "test_util.hpp"

namespace imgtool::render {
namespace {

Scene load(const char* name, int frame = 0) {
    auto d = load_scene(test::repo_path(std::string("data/scenes/") + name + ".json").string());
    EXPECT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, frame);
    EXPECT_TRUE(s.ok());
    return std::move(*s);
}

RenderResult run(const Scene& s, RenderOptions o) {
    auto r = render(s, o);
    EXPECT_TRUE(r.ok()) << r.error().describe();
    return std::move(*r);
}

// The shadow cache (ShadowCache, SceneIntersector::Occluder) changes the work, not the image:
// the same bytes with and without it, on flattened and on instanced meshes; fewer node visits;
// and, made afresh per tile, the same statistics for any thread count.
TEST(Tracer, ShadowCacheGivesTheSameImageWithFewerNodeVisits) {
    for (const char* name : {"bunny", "polygons", "animation"}) {
        auto d = load_scene(test::repo_path(std::string("data/scenes/") + name + ".json").string());
        ASSERT_TRUE(d.ok());
        for (bool instanced : {false, true}) {
            FlattenOptions fo;
            fo.instance_meshes = instanced;
            auto s = scene_at_frame(*d, 0, fo);
            ASSERT_TRUE(s.ok());
            RenderOptions o;
            o.width = 120;
            o.height = 90;
            o.threads = 1;
            const RenderResult plain = run(*s, o);
            o.shadow_cache = true;
            const RenderResult cached = run(*s, o);
            o.threads = 3;
            const RenderResult cached3 = run(*s, o);
            EXPECT_TRUE(plain.rgb == cached.rgb) << name << " instanced " << instanced;
            EXPECT_EQ(plain.stats.shadow_rays, cached.stats.shadow_rays);
            EXPECT_LT(cached.stats.node_visits, plain.stats.node_visits) << name << " instanced " << instanced;
            EXPECT_EQ(cached.stats.node_visits, cached3.stats.node_visits);
            EXPECT_EQ(cached.stats.intersection_tests, cached3.stats.intersection_tests);
        }
    }
}

TEST(Tracer, IdenticalBytesForOneTwoAndThreeThreads) {
    Scene s = load("whitted");
    for (AaMode aa : {AaMode::center, AaMode::subdivide, AaMode::adaptive, AaMode::jitter}) {
        RenderOptions o;
        o.width = 96;
        o.height = 72;
        o.aa = aa;
        o.spp = 4;
        o.threads = 1;
        RenderResult one = run(s, o);
        o.threads = 2;
        RenderResult two = run(s, o);
        o.threads = 3;
        RenderResult three = run(s, o);
        EXPECT_EQ(two.threads, 2);
        EXPECT_TRUE(one.rgb == two.rgb) << to_string(aa);
        EXPECT_TRUE(one.rgb == three.rgb) << to_string(aa);
        EXPECT_EQ(one.stats.primary_rays, three.stats.primary_rays);
        EXPECT_EQ(one.stats.shadow_rays, three.stats.shadow_rays);
    }
    // Depth of field draws random lens samples: still identical.
    Scene dof = load("dof");
    RenderOptions o;
    o.width = 64;
    o.height = 48;
    o.spp = 8;
    o.threads = 1;
    RenderResult a = run(dof, o);
    o.threads = 3;
    RenderResult b = run(dof, o);
    EXPECT_TRUE(a.rgb == b.rgb);
}

TEST(Plan, NoReflectiveOrTransmissiveMaterialMeansNoSuchRays) {
    Scene s = load("polygons");  // no kr, no kt
    RenderOptions o;
    o.width = 64;
    o.height = 48;
    RenderResult r = run(s, o);
    EXPECT_FALSE(r.plan.reflection);
    EXPECT_FALSE(r.plan.refraction);
    EXPECT_EQ(r.stats.reflection_rays, 0u);
    EXPECT_EQ(r.stats.refraction_rays, 0u);
    EXPECT_GT(r.stats.shadow_rays, 0u);
    EXPECT_EQ(r.stats.primary_rays, 64u * 48u);
    EXPECT_EQ(r.plan.accel, AccelKind::bvh);  // the torus has > 8 triangles

    // The same scene with one mirror: reflection rays appear, refraction still skipped.
    s.materials[0].kr = 0.5;
    RenderResult m = run(s, o);
    EXPECT_TRUE(m.plan.reflection);
    EXPECT_GT(m.stats.reflection_rays, 0u);
    EXPECT_EQ(m.stats.refraction_rays, 0u);
}

TEST(Plan, NoLightsMeansNoShadowRaysAndSmallScenesUseNoStructure) {
    Scene s = load("whitted");
    s.lights.clear();
    RenderOptions o;
    o.width = 40;
    o.height = 30;
    RenderResult r = run(s, o);
    EXPECT_FALSE(r.plan.shadows);
    EXPECT_EQ(r.stats.shadow_rays, 0u);
    EXPECT_EQ(r.plan.accel, AccelKind::none);
    EXPECT_EQ(r.stats.node_visits, 0u);
    EXPECT_GT(r.stats.refraction_rays, 0u);
    EXPECT_FALSE(r.plan.skipped.empty());
}

TEST(Plan, WeightAndDepthCutoffsAreCounted) {
    Scene s = load("whitted");
    RenderOptions o;
    o.width = 48;
    o.height = 36;
    o.max_depth = 0;
    RenderResult flat = run(s, o);
    EXPECT_EQ(flat.stats.reflection_rays + flat.stats.refraction_rays, 0u);
    EXPECT_GT(flat.stats.depth_cutoffs, 0u);
    o.max_depth = 10;
    o.min_weight = 0.5;  // only first bounces with kr or kt >= 0.5 survive
    RenderResult cut = run(s, o);
    EXPECT_GT(cut.stats.weight_cutoffs, 0u);
    o.min_weight = 0.0;
    RenderResult full = run(s, o);
    EXPECT_GT(full.stats.reflection_rays + full.stats.refraction_rays,
              cut.stats.reflection_rays + cut.stats.refraction_rays);
}

TEST(Plan, SubdivisionSamplesOnlyWhereTheImageIsNotFlat) {
    Scene s = load("whitted");
    RenderOptions o;
    o.width = 64;
    o.height = 48;
    o.aa = AaMode::corners;
    RenderResult corners = run(s, o);
    o.aa = AaMode::subdivide;
    RenderResult adaptive = run(s, o);
    EXPECT_GT(adaptive.stats.adaptive_subdivisions, 0u);
    // Subdivision happens at edges, not everywhere: far fewer than the 1 + 4 + 16 squares per
    // pixel that subdividing everything to 3 levels would take.
    EXPECT_LT(adaptive.stats.adaptive_subdivisions, 0.3 * 21 * 64 * 48);
    EXPECT_GT(adaptive.stats.primary_rays, corners.stats.primary_rays);
    // A flat scene (background only) adds no samples at all.
    Scene empty = s;
    empty.spheres.clear();
    empty.planes.clear();
    RenderResult none = run(empty, o);
    EXPECT_EQ(none.stats.adaptive_subdivisions, 0u);
    // Only the corner grid: (16+1)² rays per 16×16 tile, 4×3 tiles (a tile traces its own
    // border corners, so rays on tile borders are traced twice).
    EXPECT_EQ(none.stats.primary_rays, 12u * 17u * 17u);
}

void scale_scene(Scene& s, double k) {
    s.camera.eye = s.camera.eye * k;
    s.camera.look_at = s.camera.look_at * k;
    for (Sphere& sp : s.spheres) {
        sp.center = sp.center * k;
        sp.radius *= k;
    }
    for (Plane& p : s.planes) p.point = p.point * k;
    for (Light& l : s.lights) l.position = l.position * k;
    for (Texture& t : s.textures) t.scale *= k;
}

TEST(Robustness, StressSameImageAtScales1eMinus4To1e6) {
    Scene base = load("whitted");
    RenderOptions o;
    o.width = 96;
    o.height = 72;
    RenderResult ref = run(base, o);
    for (double k : {1e-4, 1e-3, 1e5, 1e6}) {
        Scene s = base;
        scale_scene(s, k);
        RenderResult r = run(s, o);
        std::size_t differ = 0;
        double sum = 0;
        for (std::size_t i = 0; i < ref.rgb.size(); ++i) {
            double d = std::abs(ref.rgb[i] - r.rgb[i]);
            sum += d;
            if (d > 1.0 / 255) ++differ;
        }
        // Tolerance: mean absolute difference below 1e-3 and at most 0.2 % of the samples off
        // by more than one 8-bit step (checker cell edges that a rounding puts either side).
        EXPECT_LT(sum / ref.rgb.size(), 1e-3) << k;
        EXPECT_LE(differ, ref.rgb.size() / 500) << k;
        EXPECT_EQ(r.stats.shadow_rays, ref.stats.shadow_rays) << k;
    }
}

TEST(Acceleration, BvhOctreeAndListRenderTheSameImage) {
    Scene s = load("bunny");
    RenderOptions o;
    o.width = 64;
    o.height = 48;
    o.accel = AccelChoice::bvh;
    RenderResult bvh = run(s, o);
    o.accel = AccelChoice::octree;
    RenderResult oct = run(s, o);
    o.accel = AccelChoice::none;
    RenderResult list = run(s, o);
    EXPECT_TRUE(bvh.rgb == list.rgb);
    EXPECT_TRUE(oct.rgb == list.rgb);
    EXPECT_LT(bvh.stats.intersection_tests * 20, list.stats.intersection_tests);
    EXPECT_GT(bvh.stats.node_visits, 0u);
}

TEST(AntiAliasing, SupersamplingConvergesToTheReference) {
    Scene s = load("whitted");
    RenderOptions o;
    o.width = 48;
    o.height = 36;
    o.aa = AaMode::jitter;
    o.spp = 256;
    RenderResult ref = run(s, o);
    auto rmse = [&](const RenderResult& r) {
        double e = 0;
        for (std::size_t i = 0; i < ref.rgb.size(); ++i) e += (ref.rgb[i] - r.rgb[i]) * (ref.rgb[i] - r.rgb[i]);
        return std::sqrt(e / ref.rgb.size());
    };
    o.spp = 1;
    o.aa = AaMode::center;
    const double e_center = rmse(run(s, o));
    o.aa = AaMode::corners;
    const double e_corners = rmse(run(s, o));
    o.aa = AaMode::subdivide;
    const double e_subdivide = rmse(run(s, o));
    o.aa = AaMode::adaptive;
    const double e_adaptive = rmse(run(s, o));
    o.aa = AaMode::jitter;
    o.spp = 16;
    const double e_jitter16 = rmse(run(s, o));
    EXPECT_LT(e_subdivide, e_center);
    EXPECT_LT(e_subdivide, e_corners);
    EXPECT_LT(e_adaptive, e_corners);
    EXPECT_LT(e_jitter16, e_center * 0.6);
}

// The adaptive sampler: 4 samples at least, 4^levels at most, per pixel; flat regions stop at
// the first check; a lower threshold never takes fewer samples; the same image for any thread
// count (IdenticalBytesForOneTwoAndThreeThreads) and for the same seed.
TEST(AntiAliasing, AdaptiveSamplingKeepsToItsCapAndRefinesOnlyWhereNeeded) {
    Scene s = load("whitted");
    RenderOptions o;
    o.width = 48;
    o.height = 36;
    o.aa = AaMode::adaptive;
    const std::uint64_t pixels = 48 * 36;
    std::uint64_t last_samples = 0;
    for (double t : {0.2, 0.05, 0.02, 0.005, 0.0}) {
        o.adaptive_threshold = t;
        for (int levels : {1, 2, 3}) {
            o.adaptive_levels = levels;
            const RenderResult r = run(s, o);
            const std::uint64_t cap = std::uint64_t(1) << (2 * levels);
            EXPECT_GE(r.stats.primary_rays, 4 * pixels) << t << " " << levels;
            EXPECT_LE(r.stats.primary_rays, cap * pixels) << t << " " << levels;
            if (levels == 1) {
                EXPECT_EQ(r.stats.primary_rays, 4 * pixels);
            }
            if (levels == 3) {
                EXPECT_GE(r.stats.primary_rays, last_samples) << t;
                last_samples = r.stats.primary_rays;
            }
        }
    }
    // Threshold 0.02, cap 64: some pixels refine, but far from all of them.
    o.adaptive_threshold = 0.02;
    o.adaptive_levels = 3;
    const RenderResult r = run(s, o);
    EXPECT_GT(r.stats.primary_rays, 4 * pixels);
    EXPECT_LT(r.stats.primary_rays, 32 * pixels);
    EXPECT_TRUE(run(s, o).rgb == r.rgb);
    // The background alone: every pixel stops at 4 samples.
    Scene empty = s;
    empty.spheres.clear();
    empty.planes.clear();
    const RenderResult flat = run(empty, o);
    EXPECT_EQ(flat.stats.primary_rays, 4 * pixels);
    EXPECT_EQ(flat.stats.adaptive_subdivisions, 0u);
}

// Progressive jittered samples: after each level, exactly one sample per stratum of the 2^l grid.
TEST(AntiAliasing, ProgressiveJitterIsStratifiedAtEveryLevel) {
    for (std::uint64_t seed : {1u, 2u, 3u, 99u}) {
        std::vector<std::uint16_t> cells(256), lens_cells(256);
        AdaptivePixel::Scratch occupied;
        std::vector<std::pair<double, double>> taken, lens_taken;
        AdaptivePixel p;
        p.rng = Pcg32(seed, 3);
        p.cells = cells.data();
        p.lens_cells = lens_cells.data();
        for (int l = 1; l <= 4; ++l) {
            // Three batches complete a level (level 1 from nothing: four single samples).
            for (int b = 0; b < (l == 1 ? 4 : 3); ++b) {
                p.refine(4, occupied, [&](double u, double v, double lu, double lv) {
                    taken.push_back({u, v});
                    lens_taken.push_back({lu, lv});
                    return Vec3{u, v, 0};
                });
            }
            ASSERT_EQ(p.level, l);
            const int g = 1 << l;
            ASSERT_EQ(p.n, g * g);
            ASSERT_EQ(taken.size(), std::size_t(g * g));
            std::vector<int> count(std::size_t(g * g), 0);
            for (const auto& [u, v] : taken) {
                ASSERT_GE(u, 0.0);
                ASSERT_LT(u, 1.0);
                ASSERT_GE(v, 0.0);
                ASSERT_LT(v, 1.0);
                ++count[std::size_t(int(v * g) * g + int(u * g))];
            }
            for (int c : count) EXPECT_EQ(c, 1) << "level " << l << " seed " << seed;
            std::vector<int> lens_count(std::size_t(g * g), 0);
            for (const auto& [u, v] : lens_taken) ++lens_count[std::size_t(int(v * g) * g + int(u * g))];
            for (int c : lens_count) EXPECT_EQ(c, 1) << "lens, level " << l << " seed " << seed;
        }
    }
}

TEST(Tracer, RejectsBadOptions) {
    Scene s = load("whitted");
    RenderOptions o;
    o.spp = 0;
    EXPECT_FALSE(render(s, o).ok());
    o.spp = 1;
    o.width = 100000;
    o.height = 100000;
    EXPECT_FALSE(render(s, o).ok());
}

}  // namespace
}  // namespace imgtool::render

namespace imgtool::render {
namespace {

// The memory breakdown of --stats: every part accounted at least at its element size.
TEST(Tracer, MemoryOfTrianglesAndBvhIsReported) {
    Scene s = load("bunny");
    RenderOptions o;
    o.width = 16;
    o.height = 12;
    const RenderResult r = run(s, o);
    ASSERT_GT(r.triangles, 1000u);
    EXPECT_EQ(r.triangles, s.triangles.size());
    EXPECT_GE(r.memory.triangle_records, r.triangles * sizeof(Triangle));
    EXPECT_GE(r.memory.leaf_triangles, r.triangles * 80);
    EXPECT_GT(r.memory.bvh_nodes, 0u);
    EXPECT_GT(r.memory.bvh4_nodes, 0u);
    EXPECT_EQ(r.memory.total(), r.memory.triangle_records + r.memory.leaf_triangles + r.memory.prim_refs +
                                    r.memory.bvh_nodes + r.memory.bvh4_nodes);
}

}  // namespace
}  // namespace imgtool::render
