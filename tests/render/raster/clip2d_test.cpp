// The course's 2D clipping (render/raster/clip2d.hpp) on the course's cases: window-edge
// coordinates and outcodes, Cohen–Sutherland lines inside, outside, touching an edge, through a
// corner and along the diagonal past a corner that the trivial reject misses, and
// Sutherland–Hodgman polygons against the rectangle and against convex windows, with every
// expected vertex computed by hand.
#include "render/raster/clip2d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace imgtool::render::raster::clip2d {
namespace {

void expect_vec(Vec2 got, double x, double y, double tol = 1e-15) {
    EXPECT_NEAR(got.x, x, tol);
    EXPECT_NEAR(got.y, y, tol);
}

void expect_polygon(const std::vector<Vec2>& got, const std::vector<Vec2>& want,
                    double tol = 1e-15) {
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
        SCOPED_TRACE(i);
        expect_vec(got[i], want[i].x, want[i].y, tol);
    }
}

const Window kCourse{};  // [−1, 1]²

TEST(Clip2d, WindowEdgeCoordinatesAndOutcodes) {
    // Course's window: WEC(0.5, 2) = (1 + x, 1 − x, 1 + y, 1 − y) = (1.5, 0.5, 3, −1) → top.
    const auto e = wec({0.5, 2}, kCourse);
    EXPECT_EQ(e, (std::array<double, 4>{1.5, 0.5, 3, -1}));
    EXPECT_EQ(outcode({0.5, 2}, kCourse), top);
    // [0, 4] × [1, 3]: WEC(5, 0) = (5 − 0, 4 − 5, 0 − 1, 3 − 0) = (5, −1, −1, 3) → right|bottom.
    const Window w{0, 4, 1, 3};
    EXPECT_EQ(wec({5, 0}, w), (std::array<double, 4>{5, -1, -1, 3}));
    EXPECT_EQ(outcode({5, 0}, w), right | bottom);
    EXPECT_EQ(outcode({-3, -3}, kCourse), left | bottom);
    EXPECT_EQ(outcode({1, -1}, kCourse), 0);  // a corner is inside (wec = 0)
}

TEST(Clip2d, LineInsideIsAcceptedUnchanged) {
    const auto s = clip_line({-0.5, 0.2}, {0.7, -0.9}, kCourse);
    ASSERT_TRUE(s);
    expect_vec(s->p1, -0.5, 0.2, 0);
    expect_vec(s->p2, 0.7, -0.9, 0);
    EXPECT_EQ(s->alpha_in, 0);
    EXPECT_EQ(s->alpha_out, 1);
}

TEST(Clip2d, LineOutsideIsTriviallyRejected) {
    EXPECT_EQ(outcode({-2, 0}, kCourse) & outcode({-1.5, 3}, kCourse), left);
    EXPECT_FALSE(clip_line({-2, 0}, {-1.5, 3}, kCourse));
    EXPECT_FALSE(clip_line({-5, 2}, {5, 2}, kCourse));  // above, across the whole width
}

TEST(Clip2d, LineTouchingAnEdge) {
    // Along the left edge x = −1: wec_L = 0 at both ends, inside.
    auto s = clip_line({-1, -0.5}, {-1, 0.5}, kCourse);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->alpha_in, 0);
    EXPECT_EQ(s->alpha_out, 1);
    // From the edge outwards: wec_L(P1) = 0, wec_L(P2) = −2, α = 0/(0 + 2) = 0: one point.
    s = clip_line({-1, 0}, {-3, 0}, kCourse);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->alpha_in, 0);
    EXPECT_EQ(s->alpha_out, 0);
    expect_vec(s->p1, -1, 0, 0);
    expect_vec(s->p2, -1, 0, 0);
}

TEST(Clip2d, LineLeavingThroughOneEdge) {
    // (0, 0) → (2, 3): right edge at α = 1/(1 + 1) = 1/2, top edge at α = 1/(1 + 2) = 1/3;
    // leaving takes the smaller: α_out = 1/3 at (2/3, 1).
    const auto s = clip_line({0, 0}, {2, 3}, kCourse);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->alpha_in, 0);
    EXPECT_DOUBLE_EQ(s->alpha_out, 1.0 / 3);
    expect_vec(s->p2, 2.0 / 3, 1);
    EXPECT_EQ(s->p2.y, 1);  // placed exactly on the edge
}

TEST(Clip2d, LineThroughTheWindowFromBothSides) {
    // (−2, 0) → (2, 0.5): left: wec −1 and 3 → α_in = −1/(−1 − 3) = 1/4 → (−1, 0.125);
    // right: 3 and −1 → α_out = 3/(3 + 1) = 3/4 → (1, 0.375).
    const auto s = clip_line({-2, 0}, {2, 0.5}, kCourse);
    ASSERT_TRUE(s);
    EXPECT_DOUBLE_EQ(s->alpha_in, 0.25);
    EXPECT_DOUBLE_EQ(s->alpha_out, 0.75);
    expect_vec(s->p1, -1, 0.125);
    expect_vec(s->p2, 1, 0.375);
    // On a general window [0, 4] × [1, 3]: (−1, 2) → (5, 2) enters at α = 1/6, leaves at 5/6.
    const auto g = clip_line({-1, 2}, {5, 2}, Window{0, 4, 1, 3});
    ASSERT_TRUE(g);
    EXPECT_DOUBLE_EQ(g->alpha_in, 1.0 / 6);
    EXPECT_DOUBLE_EQ(g->alpha_out, 5.0 / 6);
    expect_vec(g->p1, 0, 2);
    expect_vec(g->p2, 4, 2);
}

TEST(Clip2d, DiagonalPastTheCornerIsNotTriviallyRejected) {
    // P1 = (−2, 0.5) is left only, P2 = (0.5, 2) top only: the outcodes share no bit, so the
    // trivial reject lets the segment through, but α_in = −1/(−1 − 1.5) = 0.4 (left) exceeds
    // α_out = 0.5/(0.5 + 1) = 1/3 (top): it leaves y ≤ 1 before it enters x ≥ −1.
    EXPECT_EQ(outcode({-2, 0.5}, kCourse) & outcode({0.5, 2}, kCourse), 0);
    EXPECT_FALSE(clip_line({-2, 0.5}, {0.5, 2}, kCourse));
}

TEST(Clip2d, LineThroughACorner) {
    // (−2, 0) → (0, 2) meets the window only in its corner (−1, 1): α_in = α_out = 1/2.
    auto s = clip_line({-2, 0}, {0, 2}, kCourse);
    ASSERT_TRUE(s);
    EXPECT_DOUBLE_EQ(s->alpha_in, 0.5);
    EXPECT_DOUBLE_EQ(s->alpha_out, 0.5);
    expect_vec(s->p1, -1, 1);
    // (−3, −2) → (1, 2) along y = x + 1 enters by the left edge at α = 1/2 ((−1, 0)) and leaves
    // by the top edge at α = 3/4 ((0, 1)); it crosses the bottom edge's line outside, at α = 1/4.
    s = clip_line({-3, -2}, {1, 2}, kCourse);
    ASSERT_TRUE(s);
    EXPECT_DOUBLE_EQ(s->alpha_in, 0.5);
    EXPECT_DOUBLE_EQ(s->alpha_out, 0.75);
    expect_vec(s->p1, -1, 0);
    expect_vec(s->p2, 0, 1);
}

TEST(Clip2d, BadInputGivesNothing) {
    EXPECT_FALSE(clip_line({NAN, 0}, {0, 0}, kCourse));
    EXPECT_FALSE(clip_line({0, 0}, {0.5, 0}, Window{1, -1, -1, 1}));  // xmin > xmax
    EXPECT_TRUE(clip_polygon({{0, 0}, {1, 0}, {0, 1}}, Window{1, -1, -1, 1}).empty());
    EXPECT_TRUE(clip_polygon({{0, 0}, {1, 0}}, kCourse).empty());
}

TEST(Clip2d, PolygonInsideOutsideAndTouching) {
    const std::vector<Vec2> inside = {{-0.5, -0.5}, {0.5, -0.5}, {0, 1}};  // apex on the top edge
    expect_polygon(clip_polygon(inside, kCourse), inside, 0);
    EXPECT_TRUE(clip_polygon({{2, 0}, {3, 0}, {2, 1}}, kCourse).empty());
    // Not trivially outside (spans left to right) but above the window everywhere.
    EXPECT_TRUE(clip_polygon({{-3, 2}, {3, 2}, {0, 5}}, kCourse).empty());
    // Resting on the left edge from outside: only an edge in common → nothing.
    EXPECT_TRUE(clip_polygon({{-1, 0}, {-2, 0.25}, {-1, 0.5}}, kCourse).empty());
    // One vertex on the right edge, one beyond, one inside: the vertex on the edge is kept once,
    // the edge (2, 1)–(0, 1) is cut at α = 1/2 from (0, 1) → (1, 1).
    expect_polygon(clip_polygon({{1, 0}, {2, 1}, {0, 1}}, kCourse), {{1, 0}, {1, 1}, {0, 1}});
}

TEST(Clip2d, PolygonAcrossACorner) {
    // (0,0), (3,0), (0,3): right cuts (1, 0) and (1, 2); top cuts (1, 1) and (0, 1).
    const std::vector<Vec2> want = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    expect_polygon(clip_polygon({{0, 0}, {3, 0}, {0, 3}}, kCourse), want);
    // The same window as a counter-clockwise polygon, by edge normals.
    const std::vector<Vec2> square = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    expect_polygon(clip_polygon({{0, 0}, {3, 0}, {0, 3}}, square), want);
}

TEST(Clip2d, EdgeWecIsMinusNormalDotOffset) {
    // Edge (4, 0) → (0, 4) of a counter-clockwise triangle: d = (−4, 4), outer normal
    // n = (dy, −dx) = (4, 4), wec = −(n·(P − Q)) = 16 − 4x − 4y = 4·(4 − x − y).
    EXPECT_EQ(edge_wec({1, 1}, {4, 0}, {0, 4}), 8);
    EXPECT_EQ(edge_wec({3, 1}, {4, 0}, {0, 4}), 0);
    EXPECT_EQ(edge_wec({3, 3}, {4, 0}, {0, 4}), -8);
    // Bottom edge of [−1, 1]², length 2: wec = 2·(y + 1) = 2·wec_B.
    EXPECT_EQ(edge_wec({0.3, 0.5}, {-1, -1}, {1, -1}), 2 * wec({0.3, 0.5}, kCourse)[2]);
}

TEST(Clip2d, PolygonAgainstATriangleWindow) {
    // Window (0,0), (4,0), (0,4); square (1,1)–(3,3). The hypotenuse x + y ≤ 4 passes through
    // (3, 1) and (1, 3), both kept once; (3, 3) goes: the result is the triangle
    // (1,1), (3,1), (1,3) with no duplicate vertices.
    const std::vector<Vec2> window = {{0, 0}, {4, 0}, {0, 4}};
    expect_polygon(clip_polygon({{1, 1}, {3, 1}, {3, 3}, {1, 3}}, window),
                   {{1, 1}, {3, 1}, {1, 3}});
    // A wider square (1,1)–(5,2): the hypotenuse cuts (3, 1) from (1, 1)→(5, 1) at α = 1/2 and
    // (2, 2) from (1, 2)→(5, 2) at α = 1/4 (wec 4 and −12 → 4/16).
    expect_polygon(clip_polygon({{1, 1}, {5, 1}, {5, 2}, {1, 2}}, window),
                   {{1, 1}, {3, 1}, {2, 2}, {1, 2}});
}

TEST(Clip2d, SquareAgainstADiamondGivesTheDiamond) {
    // The diamond |x| + |y| ≤ 1 lies inside [−1, 1]², each edge cutting a corner off at the
    // midpoints of the square's sides: the clipped square is the diamond itself.
    const std::vector<Vec2> diamond = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    ASSERT_TRUE(is_convex_ccw(diamond));
    const std::vector<Vec2> out = clip_polygon({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}, diamond);
    ASSERT_EQ(out.size(), 4u);
    // Same cycle as the diamond, starting at whichever vertex came out first.
    std::size_t start = 0;
    while (start < 4 && !(std::abs(out[start].x - 1) < 1e-15 && std::abs(out[start].y) < 1e-15))
        ++start;
    ASSERT_LT(start, 4u);
    for (std::size_t i = 0; i < 4; ++i) {
        SCOPED_TRACE(i);
        expect_vec(out[(start + i) % 4], diamond[i].x, diamond[i].y);
    }
}

TEST(Clip2d, ConvexWindowValidation) {
    EXPECT_TRUE(is_convex_ccw({{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
    EXPECT_TRUE(is_convex_ccw({{0, 0}, {1, 0}, {2, 0}, {1, 1}}));     // collinear vertices are fine
    EXPECT_FALSE(is_convex_ccw({{0, 0}, {0, 1}, {1, 1}, {1, 0}}));    // clockwise
    EXPECT_FALSE(is_convex_ccw({{0, 0}, {2, 0}, {1, 0.5}, {1, 2}}));  // concave (reflex vertex)
    EXPECT_FALSE(is_convex_ccw({{0, 0}, {1, 0}}));
    // Pentagram: left turns everywhere, positive area, winding twice.
    std::vector<Vec2> star;
    for (int i = 0; i < 5; ++i) {
        const double a = 2 * M_PI * (2 * i) / 5;
        star.push_back({std::cos(a), std::sin(a)});
    }
    EXPECT_FALSE(is_convex_ccw(star));
    EXPECT_TRUE(clip_polygon({{0, 0}, {0.5, 0}, {0, 0.5}}, star).empty());
    EXPECT_TRUE(
        clip_polygon({{0, 0}, {0.5, 0}, {0, 0.5}}, {{0, 0}, {0, 1}, {1, 1}, {1, 0}}).empty());
}

TEST(Clip2d, RectangleAndConvexPolygonClippersAgree) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-3, 3);
    const Window w{-1, 2, -0.5, 1.5};
    const std::vector<Vec2> rect = {{-1, -0.5}, {2, -0.5}, {2, 1.5}, {-1, 1.5}};
    int nonempty = 0;
    for (int k = 0; k < 2000; ++k) {
        std::vector<Vec2> tri = {{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}};
        const auto a = clip_polygon(tri, w), b = clip_polygon(tri, rect);
        // The rectangle is clipped L, R, B, T, the polygon's edges come B, R, T, L: the same
        // cycle of vertices, starting elsewhere.
        ASSERT_EQ(a.size(), b.size()) << k;
        if (a.empty()) continue;
        ++nonempty;
        auto near = [](Vec2 p, Vec2 q) {
            return std::abs(p.x - q.x) < 1e-12 && std::abs(p.y - q.y) < 1e-12;
        };
        std::size_t shift = 0;
        while (shift < b.size() && !near(a[0], b[shift])) ++shift;
        ASSERT_LT(shift, b.size()) << k;
        for (std::size_t i = 0; i < a.size(); ++i) {
            EXPECT_NEAR(a[i].x, b[(i + shift) % b.size()].x, 1e-12);
            EXPECT_NEAR(a[i].y, b[(i + shift) % b.size()].y, 1e-12);
            const auto e = wec(a[i], w);
            for (double d : e) ASSERT_GE(d, 0);  // snapped and clamped: exactly inside
        }
    }
    EXPECT_GT(nonempty, 300);
}

}  // namespace
}  // namespace imgtool::render::raster::clip2d
