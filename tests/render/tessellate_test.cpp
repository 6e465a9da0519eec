// Tessellation of the scene's shapes (render/scene/tessellate.hpp), checked against the true
// surfaces: vertices on them, measured distance of triangle points ≤ max_error, adaptivity,
// normals and winding, watertightness, ear clipping's area and containment, the plane's
// coverage of the view, its refinement under lights and its freedom from T-junctions. Every
// checker is also shown to fail on a broken mesh.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "render/ray/shapes.hpp"
#include "render/scene/polygon.hpp"
#include "render/scene/tessellate.hpp"
#include "tessellate_checks.hpp"

namespace imgtool::render {
namespace {

using namespace tess_test;

constexpr double kPi = std::numbers::pi;

// ---- sphere ----

TEST(TessellateSphere, VerticesAndNormalsLieOnTheSphere) {
    const Sphere s{{1, -2, 3}, 2.5, 4};
    const TriangleMesh m = tessellate_sphere(s, 0.01);
    expect_well_formed(m);
    EXPECT_EQ(m.material, 4);
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const Vec3 d = m.positions[v] - s.center;
        EXPECT_NEAR(length(d), s.radius, 1e-12 * s.radius);
        EXPECT_LT(length(m.normals[v] - d / s.radius), 1e-12);
    }
}

TEST(TessellateSphere, MeasuredErrorIsWithinTheBoundAndClose) {
    const Sphere s{{0.5, 0, -1}, 2.5, 0};
    for (double max_error : {0.1, 0.01, 0.001}) {
        const TriangleMesh m = tessellate_sphere(s, max_error);
        double worst = 0;
        for_each_sample(m, [&](const Vec3& p) { worst = std::max(worst, s.radius - length(p - s.center)); });
        EXPECT_LE(worst, max_error * (1 + 1e-9)) << "max_error " << max_error;
        // Not needlessly fine: the grid's step (n → n + 2) keeps the error near the bound.
        EXPECT_GE(worst, 0.7 * max_error) << "max_error " << max_error;
    }
}

TEST(TessellateSphere, TriangleCountAdaptsToTheTolerance) {
    const Sphere unit{{0, 0, 0}, 1, 0};
    const std::size_t coarse = tessellate_sphere(unit, 0.01).triangle_count();
    const std::size_t fine = tessellate_sphere(unit, 0.001).triangle_count();
    std::printf("unit sphere: %zu triangles at max_error 0.01, %zu at 0.001\n", coarse, fine);
    EXPECT_GT(fine, 8 * coarse);  // n ∝ 1/√max_error, so ~10× the triangles
    // The same tolerance on a sphere 10× larger is the relative tolerance 10× smaller.
    EXPECT_EQ(tessellate_sphere(Sphere{{3, 3, 3}, 10, 0}, 0.01).triangle_count(), fine);
    // Limits: a huge tolerance gives the 8 × 4 minimum, zero the 1024 × 512 maximum.
    EXPECT_EQ(tessellate_sphere(unit, 5.0).triangle_count(), 8u * 4 * 2 - 2 * 8);
    EXPECT_EQ(tessellate_sphere(unit, 0.0).triangle_count(), 1024u * 512 * 2 - 2 * 1024);
}

TEST(TessellateSphere, ClosedAndCounterClockwiseFromOutside) {
    const TriangleMesh m = tessellate_sphere(Sphere{{0, 1, 0}, 3, 0}, 0.02);
    EXPECT_EQ(clockwise_triangles(m), 0u);
    EXPECT_TRUE(watertight(m, true));
    EXPECT_FALSE(watertight(m, false));  // the seam and poles repeat positions, not indices
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        ASSERT_GT(dot(facet(m, t), m.positions[m.indices[3 * t]] - Vec3{0, 1, 0}), 0);
    // The checkers can fail: one triangle missing, one turned.
    TriangleMesh holed = m;
    holed.indices.resize(holed.indices.size() - 3);
    EXPECT_FALSE(watertight(holed, true));
    TriangleMesh turned = m;
    std::swap(turned.indices[0], turned.indices[1]);
    EXPECT_EQ(clockwise_triangles(turned), 1u);
    EXPECT_FALSE(watertight(turned, true));
}

TEST(TessellateSphere, TextureCoordinatesAreTheRayTracers) {
    const Sphere s{{0, 0, 0}, 1, 0};
    const TriangleMesh m = tessellate_sphere(s, 0.01);
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const Vec3 d = m.positions[v];
        const double u = 0.5 + std::atan2(d.z, d.x) / (2 * kPi), w = 0.5 + std::asin(std::clamp(d.y, -1.0, 1.0)) / kPi;
        EXPECT_NEAR(m.uv[v][1], w, 1e-12);
        if (std::abs(d.y) < 1 - 1e-12 && std::abs(u - 1) > 1e-9 && std::abs(u) > 1e-9) {
            EXPECT_NEAR(m.uv[v][0], u, 1e-12);
        }
    }
}

// ---- box ----

TEST(TessellateBox, SixFacesOutwardAndClosed) {
    const Box b{Aabb{{-1, 0, 2}, {3, 0.5, 4}}, 2};
    const TriangleMesh m = tessellate_box(b);
    expect_well_formed(m);
    EXPECT_EQ(m.triangle_count(), 12u);
    EXPECT_EQ(m.positions.size(), 24u);
    const Vec3 c = b.box.center();
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const Vec3& p = m.positions[v];
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(p[k] == b.box.lo[k] || p[k] == b.box.hi[k]);
        // The normal is the axis of the face the vertex is on, pointing away from the centre.
        const Vec3& n = m.normals[v];
        const int axis = n.x != 0 ? 0 : (n.y != 0 ? 1 : 2);
        EXPECT_EQ(std::abs(n[axis]), 1.0);
        EXPECT_GT(n[axis] * (p[axis] - c[axis]), 0);
    }
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        EXPECT_LT(length(normalize(facet(m, t)) - m.normals[m.indices[3 * t]]), 1e-15);
    EXPECT_EQ(clockwise_triangles(m), 0u);
    EXPECT_TRUE(watertight(m, true));
    const Vec3 e = b.box.extent();
    EXPECT_NEAR(area(m), 2 * (e.x * e.y + e.y * e.z + e.z * e.x), 1e-12);
}

// ---- polygons ----

TEST(TriangulatePolygon, ConcaveLShape) {
    const Polygon p = make_polygon(tilted({{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 4}, {0, 4}}));
    const TriangleMesh m = triangulate_polygon(p);
    expect_well_formed(m);
    EXPECT_EQ(m.material, 1);
    EXPECT_TRUE(is_triangulation(p, m));
    EXPECT_NEAR(area(m), 6.0, 1e-12);
}

TEST(TriangulatePolygon, StarAndTheCheckerCatchesAFan) {
    const Polygon p = make_polygon(tilted(star(5, 2, 0.7)));
    EXPECT_TRUE(is_triangulation(p, triangulate_polygon(p)));
    // A fan from vertex 1 (an inner, reflex corner) has the right count but leaves the star.
    TriangleMesh fan = triangulate_polygon(p);
    fan.indices.clear();
    for (std::uint32_t i = 2; i + 1 < 10; ++i) fan.indices.insert(fan.indices.end(), {1, i, i + 1});
    fan.indices.insert(fan.indices.end(), {1, 9, 0});
    EXPECT_FALSE(is_triangulation(p, fan));
}

TEST(TriangulatePolygon, ClockwiseInputIsCounterClockwiseAboutItsNormal) {
    auto v = tilted({{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 4}, {0, 4}});
    std::reverse(v.begin(), v.end());
    const Polygon p = make_polygon(v);  // Newell's normal now points the other way
    EXPECT_TRUE(is_triangulation(p, triangulate_polygon(p)));
    // Given a normal that disagrees with the vertex order, the triangles follow the normal.
    Polygon q = p;
    q.normal = -p.normal;
    const TriangleMesh m = triangulate_polygon(q);
    ASSERT_EQ(m.triangle_count(), 4u);
    EXPECT_EQ(clockwise_triangles(m), 0u);
}

TEST(TriangulatePolygon, StressCollinearVerticesAndDegenerateInput) {
    // A square with a vertex in the middle of every side and two on the bottom: 10 vertices,
    // 8 triangles, none of zero area.
    const Polygon p = make_polygon(tilted({{0, 0}, {1, 0}, {2, 0}, {4, 0}, {4, 2}, {4, 4}, {2, 4}, {0, 4}, {0, 3}, {0, 2}}));
    const TriangleMesh m = triangulate_polygon(p);
    EXPECT_TRUE(is_triangulation(p, m));
    for (std::size_t t = 0; t < m.triangle_count(); ++t) EXPECT_GT(length(facet(m, t)), 1e-6);
    // All on one line: no triangles.
    Polygon line{};
    line.vertices = {{0, 0, 0}, {1, 1, 0}, {2, 2, 0}, {3, 3, 0}};
    line.normal = {0, 0, 1};
    line.drop = 2;
    EXPECT_EQ(triangulate_polygon(line).triangle_count(), 0u);
}

TEST(TriangulatePolygon, CombAndRandomStarShapedPolygons) {
    // A comb: 11 slots 0.8 wide and 9 deep cut into the top of a 24 × 10 block.
    std::vector<std::array<double, 2>> comb{{0, 0}, {24, 0}, {24, 10}};
    for (int s = 11; s >= 1; --s) comb.insert(comb.end(), {{2.0 * s, 10}, {2.0 * s, 1}, {2.0 * s - 0.8, 1}, {2.0 * s - 0.8, 10}});
    comb.push_back({0, 10});
    const Polygon c = make_polygon(tilted(comb));
    EXPECT_TRUE(is_triangulation(c, triangulate_polygon(c)));

    std::mt19937 rng(7);
    std::uniform_real_distribution<double> radius(0.2, 1.0);
    for (int trial = 0; trial < 200; ++trial) {
        const int n = 3 + trial % 58;
        std::vector<std::array<double, 2>> v;
        for (int i = 0; i < n; ++i) {
            const double a = 2 * kPi * i / n, r = radius(rng);
            v.push_back({r * std::cos(a), r * std::sin(a)});
        }
        const Polygon p = make_polygon(tilted(v));
        ASSERT_TRUE(is_triangulation(p, triangulate_polygon(p))) << "trial " << trial << ", " << n << " vertices";
    }
}

// ---- quadrics ----

TEST(TessellateQuadric, EllipsoidOnTheSurfaceWithinTheBoundAndWatertight) {
    const Quadric q = ellipsoid({1, 0.5, -1}, {2, 1, 0.5}, Mat4::identity());
    std::size_t previous = 0;
    for (double max_error : {0.01, 0.002}) {
        const TriangleMesh m = tessellate_quadric(q, max_error, camera({0, 0, 10}, {0, 0, 0}).view);
        expect_well_formed(m);
        EXPECT_EQ(m.material, 3);
        expect_on_quadric(q, m);
        const double err = measured_error(q, m);
        std::printf("ellipsoid 2×1×0.5, max_error %g: %zu triangles, measured error %.3g\n", max_error,
                    m.triangle_count(), err);
        EXPECT_LE(err, max_error);
        EXPECT_TRUE(watertight(m, false));  // welded: closed by index
        EXPECT_EQ(clockwise_triangles(m), 0u);
        EXPECT_GT(m.triangle_count(), 2 * previous);
        previous = m.triangle_count();
    }
}

TEST(TessellateQuadric, RotatedEllipsoidUsesTheCrossTerms) {
    const Quadric q = ellipsoid({-2, 3, 0.5}, {1.5, 0.4, 0.8}, Mat4::rotate({1, 1, 0.3}, 0.9));
    ASSERT_NE(q.q[3], 0);
    ASSERT_NE(q.q[4], 0);
    ASSERT_NE(q.q[5], 0);
    const TriangleMesh m = tessellate_quadric(q, 0.005, TessellationView{});
    expect_on_quadric(q, m);
    EXPECT_LE(measured_error(q, m), 0.005);
    EXPECT_TRUE(watertight(m, false));
    EXPECT_EQ(clockwise_triangles(m), 0u);
    // Its area against Knud Thomsen's formula (|relative error| ≤ 1.061 %), loosely.
    const double a = 1.5, b = 0.4, c = 0.8, pp = 1.6075;
    const double thomsen = 4 * kPi * std::pow((std::pow(a * b, pp) + std::pow(a * c, pp) + std::pow(b * c, pp)) / 3, 1 / pp);
    EXPECT_NEAR(area(m), thomsen, 0.015 * thomsen);
}

TEST(TessellateQuadric, NegatedCoefficientsTurnNormalsAndWinding) {
    Quadric q = ellipsoid({0, 0, 0}, {1, 1, 1}, Mat4::identity());
    const TriangleMesh out = tessellate_quadric(q, 0.01, TessellationView{});
    for (double& c : q.q) c = -c;
    const TriangleMesh in = tessellate_quadric(q, 0.01, TessellationView{});
    ASSERT_EQ(in.triangle_count(), out.triangle_count());
    EXPECT_EQ(clockwise_triangles(in), 0u);
    for (std::size_t v = 0; v < in.positions.size(); ++v)
        ASSERT_LT(dot(in.normals[v], in.positions[v]), 0);  // −F: ∇ points inwards
}

TEST(TessellateQuadric, NormalsAgreeWithTheRayTracer) {
    const Quadric q = ellipsoid({0, 1, 0}, {1, 2, 1.5}, Mat4::rotate({0, 0, 1}, 0.4));
    const TriangleMesh m = tessellate_quadric(q, 0.01, TessellationView{});
    ASSERT_GT(m.positions.size(), 100u);
    for (std::size_t v = 0; v < m.positions.size(); v += 37) {
        const Vec3 p = m.positions[v], n = m.normals[v];
        Ray r{p + n * 0.5, -n, 0, INFINITY};
        double best = INFINITY;
        Hit hit;
        ASSERT_TRUE(intersect(q, r, best, hit));
        EXPECT_LT(length(r.at(best) - p), 1e-9);
        EXPECT_LT(length(hit.geometric_normal - n), 1e-9);
    }
}

// Edges used once (open = their count) must lie on a face of the clip box, both ends on the
// same face; an edge used more than twice is an error too. Returns the edges breaking that.
std::size_t edges_off_the_box(const Quadric& q, const TriangleMesh& m, std::size_t& open) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> count;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        for (int e = 0; e < 3; ++e) {
            std::uint32_t a = m.indices[3 * t + e], b = m.indices[3 * t + (e + 1) % 3];
            ++count[{std::min(a, b), std::max(a, b)}];
        }
    std::size_t bad = 0;
    open = 0;
    for (const auto& [edge, c] : count) {
        if (c == 2) continue;
        ++open;
        const Vec3 &a = m.positions[edge.first], &b = m.positions[edge.second];
        bool same_face = false;
        for (int k = 0; k < 3; ++k)
            same_face |= (a[k] == q.clip.lo[k] && b[k] == q.clip.lo[k]) || (a[k] == q.clip.hi[k] && b[k] == q.clip.hi[k]);
        bad += c > 2 || !same_face;
    }
    return bad;
}

TEST(TessellateQuadric, HyperboloidClippedToItsBox) {
    // One sheet: x² + z² − y² − 1 = 0 in a box; the surface is open where the box cuts it.
    const Quadric q{{1, -1, 1, 0, 0, 0, 0, 0, 0, -1}, Aabb{{-3, -2, -2.5}, {3, 2, 3}}, 0};
    const TriangleMesh m = tessellate_quadric(q, 0.01, TessellationView{});
    expect_well_formed(m);
    expect_on_quadric(q, m);
    EXPECT_LE(measured_error(q, m), 0.01);
    EXPECT_EQ(clockwise_triangles(m), 0u);
    std::size_t open = 0;
    EXPECT_EQ(edges_off_the_box(q, m, open), 0u);
    EXPECT_GT(open, 0u);
}

TEST(TessellateQuadric, GridVerticesExactlyOnTheSurface) {
    // The unit sphere in the clip box [−1, 1]³ touches it where grid vertices lie (F = 0
    // exactly), and a cylinder in [−1, 1]² × [0, 1] has whole grid lines on it: those vertices
    // are shared, the triangles they collapse left out, and the mesh stays closed and oriented.
    const Quadric sphere{{1, 1, 1, 0, 0, 0, 0, 0, 0, -1}, Aabb{{-1, -1, -1}, {1, 1, 1}}, 0};
    for (double max_error : {0.05, 0.01}) {
        const TriangleMesh m = tessellate_quadric(sphere, max_error, TessellationView{});
        expect_on_quadric(sphere, m);
        EXPECT_EQ(clockwise_triangles(m), 0u);
        EXPECT_TRUE(watertight(m, false));
        EXPECT_LE(measured_error(sphere, m), max_error);
    }
    const Quadric cylinder{{1, 1, 0, 0, 0, 0, 0, 0, 0, -1}, Aabb{{-1, -1, 0}, {1, 1, 1}}, 0};
    const TriangleMesh m = tessellate_quadric(cylinder, 0.01, TessellationView{});
    expect_on_quadric(cylinder, m);
    EXPECT_EQ(clockwise_triangles(m), 0u);
    std::size_t open = 0;
    EXPECT_EQ(edges_off_the_box(cylinder, m, open), 0u);
    EXPECT_GT(open, 0u);
}

TEST(TessellateQuadric, UnboundedCylindersAreCutToTheViewWithAGradedTolerance) {
    // x² + y² = 1 along z and a tilted one along (1, 0, 1)/√2, no clip box: cut to the frustum's
    // box; the tolerance is max_error at the nearest distance d0 and grows like d/d0. From the
    // eye (0, 4, 8) d0 is 3 for the first and √48 − 1 ≈ 5.93 for the second: d0 = 3 is checked
    // for both (stricter for the second).
    const Aabb all{Vec3(-INFINITY), Vec3(INFINITY)};
    const Quadric along_z{{1, 1, 0, 0, 0, 0, 0, 0, 0, -1}, all, 0};
    const Quadric tilted_cyl{{0.5, 1, 0.5, 0, 0, -1, 0, 0, 0, -1}, all, 0};
    const double max_error = 0.01;
    for (double far : {30.0, 1e4}) {
        const TestCamera cam = camera({0, 4, 8}, {0, 0, 0}, 50, far);
        for (const Quadric* q : {&along_z, &tilted_cyl}) {
            const TriangleMesh m = tessellate_quadric(*q, max_error, cam.view);
            expect_well_formed(m);
            expect_on_quadric(*q, m);
            ASSERT_GT(m.triangle_count(), 100u) << "far " << far;
            EXPECT_LE(m.triangle_count(), 200000u);
            EXPECT_EQ(clockwise_triangles(m), 0u);
            double zmin = INFINITY, zmax = -INFINITY, worst = 0;
            for (const Vec3& p : m.positions) {
                zmin = std::min(zmin, p.z);
                zmax = std::max(zmax, p.z);
                ASSERT_LT(length(p - cam.eye), 2 * far);
            }
            for_each_sample(m, [&](const Vec3& p) {
                worst = std::max(worst, distance_bound(*q, p) / (max_error * std::max(1.0, length(p - cam.eye) / 3)));
            });
            EXPECT_LE(worst, 1 + 1e-9) << "far " << far;
            // Reaches far into the view: to far_distance, or (over the triangle budget) to at
            // least 32·d0 (the far part, sub-pixel there, is given up before the near accuracy).
            EXPECT_LT(zmin, -std::min(0.4 * far, 32 * 3 * 0.7));
            EXPECT_LT(zmax, 8.5);  // but not behind the camera's near corners
            std::printf("unbounded cylinder (%s), far %g: %zu triangles, worst error / tolerance %.2f\n",
                        q == &along_z ? "along z" : "tilted", far, m.triangle_count(), worst);
        }
    }
    // Looking away from it: nothing is left when the frustum's box misses it.
    const TriangleMesh away = tessellate_quadric(along_z, 0.01, camera({0, 20, 0}, {0, 40, 1}, 50, 10).view);
    EXPECT_EQ(away.triangle_count(), 0u);
}

TEST(TessellateQuadric, EmptyConeApexAndCap) {
    // No real points.
    EXPECT_EQ(tessellate_quadric(Quadric{{1, 1, 1, 0, 0, 0, 0, 0, 0, 1}, Aabb{Vec3(-INFINITY), Vec3(INFINITY)}, 0}, 0.01,
                                 TessellationView{}).triangle_count(), 0u);
    // A cone's apex (∇F = 0) on a grid vertex: finite unit normals, the triangle cap holds.
    const Quadric cone{{1, 1, -1, 0, 0, 0, 0, 0, 0, 0}, Aabb{{-1, -1, -1}, {1, 1, 1}}, 0};
    const TriangleMesh m = tessellate_quadric(cone, 0.001, TessellationView{});
    expect_well_formed(m);
    EXPECT_GT(m.triangle_count(), 1000u);
    EXPECT_LE(m.triangle_count(), 200000u);
    std::printf("cone in [-1,1]³, max_error 0.001: %zu triangles, measured error %.3g\n", m.triangle_count(),
                measured_error(cone, m));
    // A tolerance far below what 200 000 triangles can reach: the cap, still closed.
    const Quadric e = ellipsoid({0, 0, 0}, {1, 1, 1}, Mat4::identity());
    const TriangleMesh capped = tessellate_quadric(e, 1e-7, TessellationView{});
    EXPECT_LE(capped.triangle_count(), 200000u);
    EXPECT_GT(capped.triangle_count(), 100000u);
    EXPECT_TRUE(watertight(capped, false));
}

// ---- planes ----

TEST(TessellatePlane, CoversTheVisibleGroundWithoutTJunctions) {
    const Plane ground{{0, 0, 0}, {0, 1, 0}, 5};
    const TestCamera c = camera({0, 2, 6}, {0, 0, 0});
    const TriangleMesh m = tessellate_plane(ground, 0.05, c.view);
    expect_well_formed(m);
    EXPECT_EQ(m.material, 5);
    std::printf("ground plane, max_error 0.05: %zu triangles\n", m.triangle_count());
    ASSERT_GT(m.triangle_count(), 100u);
    EXPECT_LE(m.triangle_count(), 20000u);
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        ASSERT_EQ(m.positions[v].y, 0.0);
        ASSERT_EQ(m.normals[v].y, 1.0);
    }
    EXPECT_EQ(clockwise_triangles(m), 0u);
    EXPECT_EQ(uncovered_visible_points(m, c), 0u);
    EXPECT_EQ(hanging_edges(m), 0u);
    // The checkers can fail: a mesh with its near half removed misses visible points, and a
    // quad split into a T (one half of a side with its own vertex) is found.
    TriangleMesh half = m;
    half.indices.clear();
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        if (m.positions[m.indices[3 * t]].z < 0) half.indices.insert(half.indices.end(), &m.indices[3 * t], &m.indices[3 * t] + 3);
    EXPECT_GT(uncovered_visible_points(half, c), 0u);
    TriangleMesh t_junction;
    t_junction.positions = {{0, 0, 0}, {0, 0, -2}, {2, 0, -2}, {2, 0, 0}, {1, 0, 0}, {1, 0, 1}};
    t_junction.normals.assign(6, Vec3{0, 1, 0});
    t_junction.uv.assign(6, {0, 0});
    t_junction.indices = {0, 3, 2, 0, 2, 1, 0, 5, 4, 4, 5, 3};  // the big quad's edge 0–3 hangs at 4
    EXPECT_GT(hanging_edges(t_junction), 0u);
}

TEST(TessellatePlane, CellsGrowWithTheDistanceFromTheEye) {
    const Plane ground{{0, 0, 0}, {0, 1, 0}, 0};
    const TestCamera c = camera({0, 2, 6}, {0, 0, 0});
    const double eps = 0.1;
    const TriangleMesh m = tessellate_plane(ground, eps, c.view);
    double near_edge = 0, far_edge = 0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        double d = INFINITY;
        for (int k = 0; k < 3; ++k) d = std::min(d, length(m.positions[m.indices[3 * t + k]] - c.eye));
        const double l = longest_edge(m, t);
        EXPECT_LE(l, std::sqrt(2.0) * eps * d * (1 + 1e-9));  // cell edge ≤ max_error · distance
        if (d < 5) near_edge = std::max(near_edge, l);
        if (d > 50) far_edge = std::max(far_edge, l);
    }
    EXPECT_GT(far_edge, 8 * near_edge);
    // Half the tolerance, about four times the triangles.
    EXPECT_GT(tessellate_plane(ground, eps / 2, c.view).triangle_count(), 3 * m.triangle_count());
}

TEST(TessellatePlane, FinerUnderALight) {
    const Plane ground{{0, 0, 0}, {0, 1, 0}, 0};
    TestCamera c = camera({0, 2, 6}, {0, 0, 0});
    const Vec3 light{2, 0.5, -3};
    const double h = 0.5, eps = 0.1;
    auto largest_near_foot = [&](const TriangleMesh& m) {
        double l = 0;
        for (std::size_t t = 0; t < m.triangle_count(); ++t) {
            bool near = false;
            for (int k = 0; k < 3; ++k) near |= std::hypot(m.positions[m.indices[3 * t + k]].x - light.x, m.positions[m.indices[3 * t + k]].z - light.z) < 2 * h;
            if (near) l = std::max(l, longest_edge(m, t));
        }
        return l;
    };
    const TriangleMesh plain = tessellate_plane(ground, eps, c.view);
    c.view.light_positions = {light};
    const TriangleMesh lit = tessellate_plane(ground, eps, c.view);
    EXPECT_GT(largest_near_foot(plain), std::sqrt(2.0) * h / 4);
    EXPECT_LE(largest_near_foot(lit), std::sqrt(2.0) * h / 4 * (1 + 1e-9));  // cells ≤ h/4
    EXPECT_GT(lit.triangle_count(), plain.triangle_count());
    EXPECT_EQ(uncovered_visible_points(lit, c), 0u);
    EXPECT_EQ(hanging_edges(lit), 0u);
}

TEST(TessellatePlane, BehindTheCameraIsEmpty) {
    const TestCamera c = camera({0, 2, 6}, {0, 0, 0});
    // z = 20 lies behind an eye at z = 6 looking towards −z; y = 50 is beyond far_distance.
    EXPECT_EQ(tessellate_plane(Plane{{0, 0, 20}, {0, 0, 1}, 0}, 0.05, c.view).triangle_count(), 0u);
    EXPECT_EQ(tessellate_plane(Plane{{0, 0, 20}, {0, 0, -1}, 0}, 0.05, c.view).triangle_count(), 0u);
    EXPECT_EQ(tessellate_plane(Plane{{0, 200, 0}, {0, 1, 0}, 0}, 0.05, c.view).triangle_count(), 0u);
    // Looking straight up: a ceiling above the eye is seen, a floor below it is not.
    const TestCamera up = camera({0, 0, 0}, {0.01, 10, 0});
    EXPECT_GT(tessellate_plane(Plane{{0, 5, 0}, {0, 1, 0}, 0}, 0.05, up.view).triangle_count(), 0u);
    EXPECT_EQ(tessellate_plane(Plane{{0, -5, 0}, {0, 1, 0}, 0}, 0.05, up.view).triangle_count(), 0u);
}

TEST(TessellatePlane, StressGrazingViewsAndTheCap) {
    const Plane ground{{0, 0, 0}, {0, 1, 0}, 0};
    // The eye in the plane: nothing non-finite, within the cap.
    const TriangleMesh edge_on = tessellate_plane(ground, 0.05, camera({0, 0, 6}, {0, 0, 0}).view);
    expect_well_formed(edge_on);
    EXPECT_LE(edge_on.triangle_count(), 20000u);
    // Just above it, looking along it: covers what it sees out to far_distance.
    const TestCamera low = camera({0, 0.05, 6}, {0, 0.05, 0});
    const TriangleMesh grazing = tessellate_plane(ground, 0.05, low.view);
    expect_well_formed(grazing);
    EXPECT_LE(grazing.triangle_count(), 20000u);
    EXPECT_EQ(uncovered_visible_points(grazing, low), 0u);
    // A tolerance that would need millions of cells: capped, still covering, still graded.
    const TestCamera c = camera({0, 2, 6}, {0, 0, 0});
    const TriangleMesh capped = tessellate_plane(ground, 1e-4, c.view);
    EXPECT_LE(capped.triangle_count(), 20000u);
    EXPECT_GT(capped.triangle_count(), 5000u);
    EXPECT_EQ(uncovered_visible_points(capped, c), 0u);
    EXPECT_EQ(hanging_edges(capped), 0u);
}

TEST(TessellatePlane, TextureCoordinatesAreTheRayTracers) {
    const Plane p{{1, 2, 3}, normalize(Vec3{0.2, 1, -0.3}), 0};
    const TriangleMesh m = tessellate_plane(p, 0.1, camera({0, 6, 6}, {0, 0, 0}).view);
    ASSERT_GT(m.triangle_count(), 0u);
    const Vec3 a = std::abs(p.normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 e1 = normalize(cross(p.normal, a)), e2 = cross(p.normal, e1);
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const Vec3 d = m.positions[v] - p.point;
        ASSERT_NEAR(dot(d, p.normal), 0, 1e-9);
        ASSERT_NEAR(m.uv[v][0], dot(d, e1), 1e-9);
        ASSERT_NEAR(m.uv[v][1], dot(d, e2), 1e-9);
    }
    EXPECT_EQ(clockwise_triangles(m), 0u);
}

}  // namespace
}  // namespace imgtool::render
