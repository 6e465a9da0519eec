// Intersection routines: known hit distances, the stable quadratic, point in polygon on
// concave and degenerate polygons and on vertices lying on the test ray, boxes, quadrics.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "render/ray/shapes.hpp"

namespace imgtool::render {
namespace {

Ray ray(Vec3 o, Vec3 d) { return Ray{o, d, 0, INFINITY}; }

TEST(Sphere, HitsAtTheKnownDistance) {
    Sphere s{{0, 0, -10}, 2, 0};
    Hit h;
    double best = INFINITY;
    ASSERT_TRUE(intersect(s, ray({0, 0, 0}, {0, 0, -1}), best, h));
    EXPECT_DOUBLE_EQ(best, 8.0);
    EXPECT_NEAR(h.geometric_normal.z, 1.0, 1e-15);
    // Off-centre: x = 1 gives z = -10 + sqrt(3).
    best = INFINITY;
    ASSERT_TRUE(intersect(s, ray({1, 0, 0}, {0, 0, -1}), best, h));
    EXPECT_NEAR(best, 10 - std::sqrt(3.0), 1e-12);
    // Miss just outside the silhouette.
    best = INFINITY;
    EXPECT_FALSE(intersect(s, ray({2.0000001, 0, 0}, {0, 0, -1}), best, h));
}

TEST(Sphere, RayFromInsideHitsTheFarSide) {
    Sphere s{{0, 0, 0}, 1, 0};
    Hit h;
    double best = INFINITY;
    ASSERT_TRUE(intersect(s, ray({0, 0, 0}, {1, 0, 0}), best, h));
    EXPECT_DOUBLE_EQ(best, 1.0);
}

TEST(Sphere, StressFarAwaySmallSphereKeepsPrecision) {
    // A sphere of radius 1e-3 at distance 1e5: the naive b² − 4ac loses all digits here.
    Sphere s{{0, 0, -1e5}, 1e-3, 0};
    Hit h;
    double best = INFINITY;
    ASSERT_TRUE(intersect(s, ray({0.0005, 0, 0}, {0, 0, -1}), best, h));
    double expected = 1e5 - std::sqrt(1e-6 - 0.0005 * 0.0005);
    EXPECT_NEAR(best, expected, 1e-9);
}

TEST(Quadratic, StressNoCancellation) {
    double x0, x1;
    // x² − 1e8 x + 1 = 0: roots ≈ 1e-8 and 1e8; the textbook formula gives 0 for the small one.
    ASSERT_TRUE(solve_quadratic(1, -1e8, 1, x0, x1));
    EXPECT_NEAR(x0, 1e-8, 1e-20);
    EXPECT_NEAR(x1, 1e8, 1e-4);
    EXPECT_FALSE(solve_quadratic(1, 0, 1, x0, x1));
}

TEST(Quadric, SphereAsQuadricMatchesTheSphere) {
    // x² + y² + z² − 4 = 0 shifted to centre (0, 0, −10): coefficients of (P − C)² − r².
    Quadric q{{1, 1, 1, 0, 0, 0, 0, 0, 20, 100 - 4}, Aabb{Vec3(-INFINITY), Vec3(INFINITY)}, 0};
    Hit h;
    double best = INFINITY;
    ASSERT_TRUE(intersect(q, ray({1, 0, 0}, {0, 0, -1}), best, h));
    EXPECT_NEAR(best, 10 - std::sqrt(3.0), 1e-12);
    EXPECT_NEAR(length(h.geometric_normal), 1, 1e-12);
}

TEST(Quadric, ClipBoxDiscardsHitsOutside) {
    // Infinite cylinder x² + z² = 1 clipped to |y| <= 1.
    Quadric q{{1, 0, 1, 0, 0, 0, 0, 0, 0, -1}, Aabb{{-1, -1, -1}, {1, 1, 1}}, 0};
    Hit h;
    double best = INFINITY;
    EXPECT_TRUE(intersect(q, ray({0, 0.5, 5}, {0, 0, -1}), best, h));
    EXPECT_DOUBLE_EQ(best, 4.0);
    best = INFINITY;
    EXPECT_FALSE(intersect(q, ray({0, 1.5, 5}, {0, 0, -1}), best, h));
}

TEST(Plane, StressHitDistanceAndParallelRays) {
    Plane p{{0, -1, 0}, {0, 1, 0}, 0};
    Hit h;
    double best = INFINITY;
    ASSERT_TRUE(intersect(p, ray({0, 1, 0}, normalize(Vec3{0, -1, 1})), best, h));
    EXPECT_NEAR(best, 2 * std::sqrt(2.0), 1e-12);
    best = INFINITY;
    EXPECT_FALSE(intersect(p, ray({0, 1, 0}, {1, 0, 0}), best, h));
}

TEST(Box, EntersTheRightFaceAndWorksFromInside) {
    Box b{{{-1, -1, -1}, {1, 1, 1}}, 0};
    Hit h;
    double best = INFINITY;
    Ray r = ray({5, 0.3, 0.2}, {-1, 0, 0});
    ASSERT_TRUE(intersect(b, r, RayPre(r), best, h));
    EXPECT_DOUBLE_EQ(best, 4.0);
    EXPECT_EQ(h.geometric_normal, (Vec3{1, 0, 0}));
    best = INFINITY;
    Ray in = ray({0, 0, 0}, {0, 1, 0});
    ASSERT_TRUE(intersect(b, in, RayPre(in), best, h));
    EXPECT_DOUBLE_EQ(best, 1.0);
}

TEST(PointInPolygon, ConvexSquare) {
    std::vector<double> sq = {0, 0, 1, 0, 1, 1, 0, 1};
    EXPECT_TRUE(point_in_polygon(sq, 0.5, 0.5));
    EXPECT_FALSE(point_in_polygon(sq, 1.5, 0.5));
    EXPECT_FALSE(point_in_polygon(sq, -0.5, 0.5));
    EXPECT_FALSE(point_in_polygon(sq, 0.5, 1.5));
}

TEST(PointInPolygon, ConcaveUShape) {
    // A "U": the notch between x = 1 and 2 above y = 1 is outside.
    std::vector<double> u = {0, 0, 3, 0, 3, 3, 2, 3, 2, 1, 1, 1, 1, 3, 0, 3};
    EXPECT_TRUE(point_in_polygon(u, 0.5, 2.5));
    EXPECT_TRUE(point_in_polygon(u, 2.5, 2.5));
    EXPECT_TRUE(point_in_polygon(u, 1.5, 0.5));
    EXPECT_FALSE(point_in_polygon(u, 1.5, 2.0));  // in the notch: the ray crosses two edges
    EXPECT_FALSE(point_in_polygon(u, 4.0, 2.0));
}

TEST(PointInPolygon, VerticesOnTheTestRayCountOnce) {
    // Diamond with vertices at (2, 0) and (-2, 0) on the horizontal line through the origin:
    // the test ray along +x from (0, 0) passes exactly through the vertex (2, 0).
    std::vector<double> diamond = {2, 0, 0, 2, -2, 0, 0, -2};
    EXPECT_TRUE(point_in_polygon(diamond, 0, 0));
    // From (-3, 0) the ray passes through both side vertices: outside (an even count).
    EXPECT_FALSE(point_in_polygon(diamond, -3, 0));
    // A spike touching the ray at its tip from above: vertex (1, 0) of a concave polygon.
    std::vector<double> spike = {-1, -1, 3, -1, 3, 2, 1, 0, -1, 2};
    EXPECT_TRUE(point_in_polygon(spike, 0, 0));
    EXPECT_FALSE(point_in_polygon(spike, 1, 1));  // above the spike tip, in the notch
    // A horizontal edge lying on the ray.
    std::vector<double> step = {-1, -1, 2, -1, 2, 0, 4, 0, 4, 1, -1, 1};
    EXPECT_TRUE(point_in_polygon(step, 0, 0));
    EXPECT_FALSE(point_in_polygon(step, 5, 0));
}

TEST(Polygon, StressDegeneratePolygonsAreRejected) {
    Polygon line;
    line.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    EXPECT_FALSE(prepare_polygon(line));
    Polygon two;
    two.vertices = {{0, 0, 0}, {1, 0, 0}};
    EXPECT_FALSE(prepare_polygon(two));
    Polygon bent;
    bent.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5}};
    EXPECT_FALSE(prepare_polygon(bent));
}

TEST(Polygon, ConcaveStarIn3D) {
    // An L-shaped polygon in the plane x = 2 (the x axis is dropped for the 2-D test).
    Polygon p;
    p.vertices = {{2, 0, 0}, {2, 0, 2}, {2, 1, 2}, {2, 1, 1}, {2, 2, 1}, {2, 2, 0}};
    p.material = 0;
    ASSERT_TRUE(prepare_polygon(p));
    EXPECT_EQ(p.drop, 0);
    Hit h;
    double best = INFINITY;
    EXPECT_TRUE(intersect(p, ray({0, 0.5, 1.5}, {1, 0, 0}), best, h));
    EXPECT_DOUBLE_EQ(best, 2.0);
    best = INFINITY;
    EXPECT_FALSE(intersect(p, ray({0, 1.5, 1.5}, {1, 0, 0}), best, h));  // the cut-out corner
}

TEST(Triangle, BarycentricsAndDistance) {
    Triangle t{};
    t.p[0] = {0, 0, -5};
    t.p[1] = {1, 0, -5};
    t.p[2] = {0, 1, -5};
    Hit h;
    double best = INFINITY;
    Ray r = ray({0.25, 0.5, 0}, {0, 0, -1});
    ASSERT_TRUE(intersect(t, r, RayPre(r), best, h));
    EXPECT_DOUBLE_EQ(best, 5.0);
    EXPECT_NEAR(h.u, 0.25, 1e-15);
    EXPECT_NEAR(h.v, 0.5, 1e-15);
    best = INFINITY;
    Ray miss = ray({0.6, 0.6, 0}, {0, 0, -1});
    EXPECT_FALSE(intersect(t, miss, RayPre(miss), best, h));
}

}  // namespace
}  // namespace imgtool::render
