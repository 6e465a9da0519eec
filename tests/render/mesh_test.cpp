// Watertightness of the triangle test (no ray through a shared edge or vertex misses every
// triangle sharing it), the BVH and octree against brute force, parametric tessellation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "render/ray/intersect.hpp"
#include "render/scene/mesh.hpp"
#include "render/ray/shapes.hpp"
#include "render/ray/triangle_pack.hpp"
#include "test_util.hpp"

namespace imgtool::render {
namespace {

// A fan of triangles around a centre vertex, perturbed so the shared edges are at odd angles
// and slightly out of plane (a ray from above never meets a silhouette edge, where missing
// both triangles would be right).
std::vector<Triangle> fan(int n, Vec3 c, double r) {
    std::vector<Triangle> tris;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> jit(-0.2, 0.2);
    std::vector<Vec3> rim;
    for (int i = 0; i < n; ++i) {
        double a = 2 * M_PI * (i + jit(rng)) / n;
        rim.push_back(c + Vec3{r * std::cos(a), r * std::sin(a), 0.05 * r * jit(rng)});
    }
    for (int i = 0; i < n; ++i) {
        Triangle t{};
        t.p[0] = c;
        t.p[1] = rim[i];
        t.p[2] = rim[(i + 1) % n];
        tris.push_back(t);
    }
    return tris;
}

// The three paths of the watertight test: one Triangle at a time, and the instanced meshes'
// packs of four (render/ray/triangle_pack.hpp) in scalar code and in AVX2 lanes.
enum class TestPath { triangle, pack_scalar, pack_avx2 };
std::vector<TestPath> test_paths() {
    std::vector<TestPath> p{TestPath::triangle, TestPath::pack_scalar};
    if (pack_simd_available()) p.push_back(TestPath::pack_avx2);
    return p;
}

// The triangles with their vertices rounded to float (what packs store), so that rays aimed
// at their edges aim at the stored edges.
std::vector<Triangle> float_rounded(std::vector<Triangle> tris) {
    for (Triangle& t : tris)
        for (Vec3& v : t.p) v = {double(float(v.x)), double(float(v.y)), double(float(v.z))};
    return tris;
}

bool hits_any(const std::vector<Triangle>& tris, const Ray& r, TestPath path = TestPath::triangle) {
    RayPre pre(r);
    if (path == TestPath::triangle) {
        for (const Triangle& t : tris) {
            double best = INFINITY;
            Hit h;
            if (intersect(t, r, pre, best, h)) return true;
        }
        return false;
    }
    for (std::size_t b = 0; b < tris.size(); b += 4) {
        TrianglePack pk{};
        const int lanes = int(std::min<std::size_t>(4, tris.size() - b));
        for (int l = 0; l < lanes; ++l)
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a) pk.p[k][a][l] = float(tris[b + std::size_t(l)].p[k][a]);
        double best = INFINITY;
        Hit h;
        const int hit = path == TestPath::pack_avx2 ? intersect_pack_avx2(pk, lanes, r, pre, best, h)
                                                    : intersect_pack_scalar(pk, lanes, r, pre, best, h);
        if (hit >= 0) return true;
    }
    return false;
}

TEST(Watertight, StressRaysThroughSharedEdgesNeverMissBoth) {
    // Every ray aims at a point exactly on a shared edge (a lerp of its two end points, in
    // floating point) or exactly at the shared centre vertex, from random origins.
    for (TestPath path : test_paths())
    for (double scale : {1e-3, 1.0, 1e5}) {
        auto tris = float_rounded(fan(12, Vec3{0.3, -0.2, -4} * scale, 1.5 * scale));
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> u(0, 1), o(-3, 3);
        int misses = 0, rays = 0;
        for (int k = 0; k < 20000; ++k) {
            const Triangle& t = tris[k % tris.size()];
            Vec3 target = k % 7 == 0 ? t.p[0] : lerp(t.p[0], t.p[1], u(rng));
            Vec3 origin = Vec3{o(rng), o(rng), 0} * scale + Vec3{0, 0, (2 + u(rng) * 3) * scale};
            Ray r{origin, target - origin, 0, INFINITY};
            ++rays;
            if (!hits_any(tris, r, path)) ++misses;
        }
        EXPECT_EQ(misses, 0) << "path " << int(path) << ", scale " << scale << ": " << misses << " of " << rays
                             << " rays leaked";
    }
}

TEST(Watertight, StressCountsAtLeastOneHitOnTheSharedVertexOfAGrid) {
    // A 2×2 grid of quads (8 triangles) sharing the centre vertex; rays exactly through the
    // centre vertex and along the grid lines.
    std::vector<Triangle> tris;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            Vec3 a{double(i - 1), double(j - 1), 0}, b = a + Vec3{1, 0, 0}, c = a + Vec3{1, 1, 0}, d = a + Vec3{0, 1, 0};
            Triangle t1{}, t2{};
            t1.p[0] = a; t1.p[1] = b; t1.p[2] = c;
            t2.p[0] = a; t2.p[1] = c; t2.p[2] = d;
            tris.push_back(t1);
            tris.push_back(t2);
        }
    for (TestPath path : test_paths())
    for (double x : {0.0, 0.5, -0.5, 0.25}) {
        for (Vec3 dir : {Vec3{0, 0, -1}, normalize(Vec3{0.3, 0.1, -1}), normalize(Vec3{-0.7, 0.2, -0.2})}) {
            Vec3 target{x, 0, 0};
            Ray r{target - 3.0 * dir, dir, 0, INFINITY};
            EXPECT_TRUE(hits_any(tris, r, path)) << "x " << x << ", path " << int(path);
            Vec3 t2{0, x, 0};
            Ray r2{t2 - 3.0 * dir, dir, 0, INFINITY};
            EXPECT_TRUE(hits_any(tris, r2, path)) << "y " << x << ", path " << int(path);
        }
    }
}

Scene random_scene(int spheres, int tris) {
    Scene s;
    s.materials.push_back(Material{});
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> p(-10, 10), r(0.05, 0.8);
    for (int i = 0; i < spheres; ++i) s.spheres.push_back({{p(rng), p(rng), p(rng)}, r(rng), 0});
    for (int i = 0; i < tris; ++i) {
        Triangle t{};
        Vec3 c{p(rng), p(rng), p(rng)};
        for (auto& v : t.p) v = c + Vec3{r(rng), r(rng), -r(rng)};
        t.material = 0;
        s.triangles.push_back(t);
    }
    return s;
}

TEST(Acceleration, BvhAndOctreeAgreeWithBruteForce) {
    Scene s = random_scene(300, 700);
    SceneIntersector none(s, AccelKind::none), bvh(s, AccelKind::bvh), oct(s, AccelKind::octree);
    ASSERT_GT(bvh.bvh().nodes().size(), 100u);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> d(-1, 1);
    Stats sn, sb, so;
    int hits = 0;
    for (int i = 0; i < 3000; ++i) {
        Ray r{{d(rng) * 12, d(rng) * 12, 15}, normalize(Vec3{d(rng), d(rng), -1.5}), 0, INFINITY};
        Hit a, b, c;
        bool ha = none.nearest(r, a, sn), hb = bvh.nearest(r, b, sb), hc = oct.nearest(r, c, so);
        ASSERT_EQ(ha, hb);
        ASSERT_EQ(ha, hc);
        EXPECT_EQ(none.occluded(r, sn), ha);
        EXPECT_EQ(bvh.occluded(r, sb), ha);
        EXPECT_EQ(oct.occluded(r, so), ha);
        if (ha) {
            ++hits;
            EXPECT_EQ(a.t, b.t);
            EXPECT_EQ(a.t, c.t);
        }
    }
    EXPECT_GT(hits, 500);
    // The structures must actually cut the work: far fewer primitive tests than brute force.
    EXPECT_LT(sb.intersection_tests * 5, sn.intersection_tests);
    EXPECT_LT(so.intersection_tests * 2, sn.intersection_tests);
}

TEST(Parametric, TorusNormalsPointOutwards) {
    const double R = 2, r = 0.5;
    auto tris = tessellate([&](double u, double v) {
        return Vec3{(R + r * std::cos(v)) * std::cos(u), r * std::sin(v), (R + r * std::cos(v)) * std::sin(u)};
    }, 0, 2 * M_PI, 0, 2 * M_PI, 32, 16, 0);
    EXPECT_EQ(tris->size(), 32u * 16u * 2u);
    for (const Triangle& t : *tris) {
        for (int k = 0; k < 3; ++k) {
            // The exact outward normal of the torus at p: p minus its tube centre, normalised.
            Vec3 p = t.p[k];
            Vec3 ring = normalize(Vec3{p.x, 0, p.z}) * R;
            Vec3 n = normalize(p - ring);
            EXPECT_GT(std::abs(dot(n, t.n[k])), 0.999);
        }
    }
}

TEST(Obj, LoadsTheBunnyAndReportsMissingFiles) {
    auto m = load_obj(test::repo_path("data/meshes/bunny.obj").string(), true, 0);
    ASSERT_TRUE(m.ok()) << m.error().describe();
    EXPECT_GT((*m)->size(), 3000u);
    auto missing = load_obj("/nonexistent/x.obj", true, 0);
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().kind, ErrorKind::file_not_found);
}

TEST(Acceleration, FourWideBvhFindsTheHitsOfTheBinaryOne) {
    Scene s = random_scene(300, 3000);
    SceneIntersector world(s, AccelKind::bvh);
    ASSERT_GT(world.bvh4().size(), 10u);
    // Every binary node with a 4-wide counterpart is a subtree root of the same primitives.
    std::size_t mapped = 0;
    for (std::uint32_t i = 0; i < world.bvh().nodes().size(); ++i)
        mapped += world.bvh4().from_binary(i) != Bvh4::kNone;
    EXPECT_EQ(mapped, world.bvh4().size());
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> d(-1, 1);
    Stats wide_stats, binary_stats;
    int hits = 0;
    for (int i = 0; i < 5000; ++i) {
        // Rays from all sides, some starting inside the cloud, some axis-parallel.
        Vec3 o{d(rng) * 14, d(rng) * 14, d(rng) * 14};
        Vec3 dir{d(rng), d(rng), d(rng)};
        if (i % 7 == 0) dir = {0, 0, d(rng) < 0 ? -1.0 : 1.0};
        Ray r{o, normalize(dir), 0, INFINITY};
        Hit a, b;
        world.use_wide_bvh(true);
        const bool ha = world.nearest(r, a, wide_stats);
        const bool oa = world.occluded(r, wide_stats);
        world.use_wide_bvh(false);
        const bool hb = world.nearest(r, b, binary_stats);
        const bool ob = world.occluded(r, binary_stats);
        ASSERT_EQ(ha, hb) << "ray " << i;
        EXPECT_EQ(oa, ha);
        EXPECT_EQ(ob, hb);
        if (ha) {
            ++hits;
            EXPECT_EQ(a.t, b.t);
        }
    }
    EXPECT_GT(hits, 500);
    EXPECT_GT(wide_stats.node_visits, 0u);
    EXPECT_EQ(wide_stats.intersection_tests > 0, binary_stats.intersection_tests > 0);
}

// The parallel build (the two subtrees of large nodes at once) gives the tree of the serial
// one, node for node, and the same leaf order.
TEST(Acceleration, BvhBuildIsTheSameForAnyThreadCount) {
    std::mt19937 gen(5);
    std::uniform_real_distribution<double> u(-10, 10), s(0.01, 0.3);
    const std::size_t n = 150000;  // large enough for parallel subtrees in the top levels
    std::vector<PrimRef> prims(n);
    std::vector<Aabb> boxes(n);
    for (std::size_t i = 0; i < n; ++i) {
        prims[i] = {PrimKind::triangle, std::uint32_t(i)};
        const Vec3 c{u(gen), u(gen) * 0.3, u(gen)};
        boxes[i].extend(c - Vec3(s(gen)));
        boxes[i].extend(c + Vec3(s(gen)));
    }
    Bvh serial, parallel3;
    BvhOptions one;
    one.threads = 1;
    BvhOptions many;
    many.threads = 3;
    serial.build(prims, boxes, one);
    parallel3.build(prims, boxes, many);
    ASSERT_EQ(serial.nodes().size(), parallel3.nodes().size());
    EXPECT_EQ(serial.depth(), parallel3.depth());
    for (std::size_t i = 0; i < serial.nodes().size(); ++i) {
        const BvhNode &a = serial.nodes()[i], &b = parallel3.nodes()[i];
        ASSERT_TRUE(a.offset == b.offset && a.count == b.count && a.axis == b.axis &&
                    std::equal(a.lo, a.lo + 3, b.lo) && std::equal(a.hi, a.hi + 3, b.hi))
            << "node " << i;
    }
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(serial.prims()[i].index, parallel3.prims()[i].index) << i;
}

TEST(Acceleration, SiblingNodesShareACacheLine) {
    Scene s = random_scene(100, 500);
    SceneIntersector world(s, AccelKind::bvh);
    const auto& nodes = world.bvh().nodes();
    ASSERT_GT(nodes.size(), 50u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(nodes.data()) % 64, 0u);
    std::size_t inner = 0;
    for (const BvhNode& n : nodes) {
        if (n.count > 0 || &n == &nodes[1]) continue;  // leaves; slot 1 is padding
        ++inner;
        EXPECT_EQ(n.offset % 2, 0u);  // the pair starts a 64-byte line
        ASSERT_LT(n.offset + 1, nodes.size());
        // The children lie inside their parent.
        for (std::uint32_t c : {n.offset, n.offset + 1})
            for (int k = 0; k < 3; ++k) {
                EXPECT_GE(nodes[c].lo[k], n.lo[k]);
                EXPECT_LE(nodes[c].hi[k], n.hi[k]);
            }
    }
    EXPECT_GT(inner, 20u);
}

// Packs of four triangles: the AVX2 lanes find the hit of the scalar loop over the lanes, bit for
// bit (t, u, v and lane), on random triangles and rays, with partly filled packs and ties.
TEST(TrianglePack, Avx2LanesFindTheScalarLoopsHitsBitForBit) {
    if (!pack_simd_available()) GTEST_SKIP() << "no AVX2 on this CPU (the scalar path is the only one)";
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> p(-1, 1);
    std::uniform_real_distribution<double> d(-1, 1);
    int hits = 0, ties = 0;
    for (int k = 0; k < 20000; ++k) {
        TrianglePack pk{};
        for (int l = 0; l < 4; ++l)
            for (int v = 0; v < 3; ++v)
                for (int a = 0; a < 3; ++a) pk.p[v][a][l] = p(rng);
        if (k % 5 == 0) {  // two lanes with the same triangle: the lower lane must win
            for (int v = 0; v < 3; ++v)
                for (int a = 0; a < 3; ++a) pk.p[v][a][3] = pk.p[v][a][1];
        }
        const int lanes = 1 + k % 4;
        Ray r{{d(rng) * 0.3, d(rng) * 0.3, 3}, normalize(Vec3{d(rng) * 0.3, d(rng) * 0.3, -1}), 1e-4, INFINITY};
        if (k % 3 == 0) r.dir = normalize(Vec3{d(rng), d(rng), d(rng)});
        const RayPre pre(r);
        double best_a = k % 7 == 0 ? 3.0 : INFINITY, best_b = best_a;
        Hit ha, hb;
        const int la = intersect_pack_avx2(pk, lanes, r, pre, best_a, ha);
        const int lb = intersect_pack_scalar(pk, lanes, r, pre, best_b, hb);
        ASSERT_EQ(la, lb) << k;
        EXPECT_EQ(best_a, best_b) << k;
        if (la < 0) continue;
        ++hits;
        ties += (k % 5 == 0 && lanes == 4 && la == 1);
        EXPECT_EQ(ha.t, hb.t) << k;
        EXPECT_EQ(ha.u, hb.u) << k;
        EXPECT_EQ(ha.v, hb.v) << k;
    }
    EXPECT_GT(hits, 2000);
    EXPECT_GT(ties, 10);
}

// The compact mesh (render/scene/compact_mesh.hpp): equal vertices stored once, each triangle
// expanded back with the float-rounded values of its input, one material and smooth flag.
TEST(CompactMesh, SharesEqualVerticesAndExpandsTrianglesBack) {
    std::vector<Triangle> tris = fan(12, {0.1, 0.2, 0.3}, 1.0 / 3);  // 13 distinct positions
    for (Triangle& t : tris) {
        t.has_normals = true;
        for (Vec3& n : t.n) n = {0, 0, 1};
        t.material = 2;
    }
    const CompactMesh m = CompactMesh::from_triangles(tris);
    ASSERT_EQ(m.size(), tris.size());
    EXPECT_EQ(m.positions.size(), 13u);
    EXPECT_EQ(m.normals.size(), 13u);
    EXPECT_TRUE(m.uvs.empty());
    EXPECT_EQ(m.material, 2);
    for (std::size_t i = 0; i < tris.size(); ++i) {
        const Triangle t = m.triangle(i);
        EXPECT_TRUE(t.has_normals);
        EXPECT_EQ(t.material, 2);
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) {
                EXPECT_EQ(t.p[k][a], double(float(tris[i].p[k][a])));
                EXPECT_EQ(t.n[k][a], tris[i].n[k][a]);
            }
    }
    // Texture coordinates split a vertex that has two of them.
    tris[0].uv[0][0] = 0.5;
    const CompactMesh textured = CompactMesh::from_triangles(tris);
    EXPECT_EQ(textured.uvs.size(), textured.positions.size());
    EXPECT_EQ(textured.positions.size(), 14u);
    EXPECT_EQ(textured.triangle(0).uv[0][0], 0.5);
    // The bunny: about half as many vertices as triangles, all faces in range.
    auto bunny = load_obj(test::repo_path("data/meshes/bunny.obj").string(), true, 0);
    ASSERT_TRUE(bunny.ok());
    const CompactMesh& b = **bunny;
    EXPECT_LT(b.positions.size(), b.size() * 6 / 10);
    for (const auto& f : b.faces)
        for (std::uint32_t v : f) ASSERT_LT(v, b.positions.size());
    EXPECT_LT(double(b.bytes()) / double(b.size()), 40.0);
}

}  // namespace
}  // namespace imgtool::render
