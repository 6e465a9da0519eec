// Homogeneous clipping (render/raster/clip.hpp): window-edge coordinates and outcodes, polygons
// inside / outside / touching a plane / across a corner with their clip points and varyings
// computed by hand, w near 0 and behind the eye through a real projection, bit-identical shared
// edges, thousands of random triangles, lines with their α, and agreement with the 2D clipper.
#include "render/raster/clip.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "render/raster/clip2d.hpp"
#include "render/raster/transform.hpp"

namespace imgtool::render::raster {
namespace {

ClipVertex cv(float x, float y, float z, float w, std::initializer_list<float> v = {}) {
    ClipVertex p;
    p.x = x;
    p.y = y;
    p.z = z;
    p.w = w;
    std::size_t i = 0;
    for (float f : v) p.v[i++] = f;
    return p;
}

std::uint8_t union_outcode(const std::vector<ClipVertex>& poly) {
    std::uint8_t u = 0;
    for (const ClipVertex& p : poly) u |= outcode(p);
    return u;
}

ClippedPolygon clip(const std::vector<ClipVertex>& poly, int varyings = 0) {
    ClippedPolygon out;
    clip_polygon(poly.data(), int(poly.size()), union_outcode(poly), varyings, out);
    return out;
}

void expect_position(const ClipVertex& p, float x, float y, float z, float w) {
    EXPECT_FLOAT_EQ(p.x, x);
    EXPECT_FLOAT_EQ(p.y, y);
    EXPECT_FLOAT_EQ(p.z, z);
    EXPECT_FLOAT_EQ(p.w, w);
}

bool bit_equal(const ClipVertex& a, const ClipVertex& b) {
    return std::bit_cast<std::uint32_t>(a.x) == std::bit_cast<std::uint32_t>(b.x) &&
           std::bit_cast<std::uint32_t>(a.y) == std::bit_cast<std::uint32_t>(b.y) &&
           std::bit_cast<std::uint32_t>(a.z) == std::bit_cast<std::uint32_t>(b.z) &&
           std::bit_cast<std::uint32_t>(a.w) == std::bit_cast<std::uint32_t>(b.w);
}

// The property every clipped vertex must have: finite, inside all six planes up to
// −1e−6·|w|, and no NaN in the interpolated varyings.
void expect_inside(const ClipVertex& p, int varyings) {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
                std::isfinite(p.w));
    for (int i = 0; i < kClipPlanes; ++i)
        ASSERT_GE(wec(p, i), -1e-6f * std::abs(p.w))
            << "plane " << i << " at (" << p.x << ", " << p.y << ", " << p.z << ", " << p.w << ")";
    for (int i = 0; i < varyings; ++i) ASSERT_TRUE(std::isfinite(p.v[std::size_t(i)]));
}

void expect_no_consecutive_duplicates(const ClippedPolygon& out) {
    for (int i = 0; i < out.size; ++i)
        EXPECT_FALSE(bit_equal(out.v[std::size_t(i)], out.v[std::size_t((i + 1) % out.size)]))
            << "vertex " << i;
}

TEST(Clip, WindowEdgeCoordinatesAndOutcodes) {
    // P = (0.5, −2, 0, 1): WEC = (w+x, w−x, w+y, w−y, w+z, w−z) = (1.5, 0.5, −1, 3, 1, 1).
    const ClipVertex p = cv(0.5f, -2, 0, 1);
    const float want[6] = {1.5f, 0.5f, -1, 3, 1, 1};
    for (int i = 0; i < 6; ++i) EXPECT_EQ(wec(p, i), want[i]) << i;
    EXPECT_EQ(outcode(p), clip_bottom);
    EXPECT_EQ(outcode(cv(3, 3, -3, 2)), clip_right | clip_top | clip_near);
    EXPECT_EQ(outcode(cv(1, -1, 1, 1)), 0);  // on three planes: inside (wec = 0)
    // Behind the eye (w < 0) even the origin of x, y, z is outside: w ± 0 < 0 on every plane.
    EXPECT_EQ(outcode(cv(0, 0, 0, -1)), 63);
    EXPECT_EQ(outcode(cv(NAN, 0, 0, 1)), clip_left | clip_right);  // NaN is never inside
}

TEST(Clip, PolygonFullyInsideIsUnchanged) {
    const std::vector<ClipVertex> tri = {cv(-0.5f, -0.5f, 0, 1, {1}), cv(0.5f, -0.5f, 0.2f, 1, {2}),
                                         cv(0, 0.5f, -0.9f, 1, {3})};
    ASSERT_EQ(union_outcode(tri), 0);  // trivial accept
    for (std::uint8_t planes : {std::uint8_t(0), std::uint8_t(63)}) {
        ClippedPolygon out;
        clip_polygon(tri.data(), 3, planes, 1, out);
        ASSERT_EQ(out.size, 3);
        for (int i = 0; i < 3; ++i) {
            EXPECT_TRUE(bit_equal(out.v[std::size_t(i)], tri[std::size_t(i)]));
            EXPECT_EQ(out.v[std::size_t(i)].v[0], tri[std::size_t(i)].v[0]);
        }
    }
}

TEST(Clip, PolygonFullyOutsideIsEmpty) {
    const std::vector<ClipVertex> tri = {cv(2, 0, 0, 1), cv(3, 1, 0, 1), cv(2.5f, -1, 0, 1)};
    EXPECT_NE(outcode(tri[0]) & outcode(tri[1]) & outcode(tri[2]), 0);  // trivial reject
    EXPECT_EQ(clip(tri).size, 0);
    // Outside the right plane at one end and the left at the other: no common bit, but the
    // triangle is above the top plane everywhere.
    const std::vector<ClipVertex> above = {cv(-3, 2, 0, 1), cv(3, 2, 0, 1), cv(0, 5, 0, 1)};
    EXPECT_EQ(clip(above).size, 0);
}

TEST(Clip, VertexOnAPlaneIsKeptOnceWithoutZeroLengthEdges) {
    // V0 = (1, 0, 0, 1) lies on the right plane, V1 = (2, 1, 0, 1) is outside, V2 = (0, 1, 0, 1)
    // inside. Edge V0→V1 adds nothing (V0 is on the plane); edge V1→V2 is cut from V2 with
    // α = 1/(1 + 1) = 1/2 at (1, 1, 0, 1). Result: V0, (1, 1, 0, 1), V2.
    const std::vector<ClipVertex> tri = {cv(1, 0, 0, 1, {10}), cv(2, 1, 0, 1, {20}),
                                         cv(0, 1, 0, 1, {30})};
    const ClippedPolygon out = clip(tri, 1);
    ASSERT_EQ(out.size, 3);
    EXPECT_TRUE(bit_equal(out.v[0], tri[0]));
    expect_position(out.v[1], 1, 1, 0, 1);
    EXPECT_FLOAT_EQ(out.v[1].v[0], 25);
    EXPECT_TRUE(bit_equal(out.v[2], tri[2]));
    expect_no_consecutive_duplicates(out);

    // Touching the volume only in a vertex or along an edge leaves nothing (degenerate → 0).
    EXPECT_EQ(clip({cv(1, 0, 0, 1), cv(2, 1, 0, 1), cv(2, -1, 0, 1)}).size, 0);
    EXPECT_EQ(clip({cv(1, 0, 0, 1), cv(1, 0.5f, 0, 1), cv(2, 0.2f, 0, 1)}).size, 0);
    // Resting on the plane from inside: unchanged.
    const std::vector<ClipVertex> rest = {cv(1, 0, 0, 1), cv(1, 0.5f, 0, 1), cv(0, 0.2f, 0, 1)};
    const ClippedPolygon r = clip(rest);
    ASSERT_EQ(r.size, 3);
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(bit_equal(r.v[std::size_t(i)], rest[std::size_t(i)]));
}

TEST(Clip, TriangleAcrossACornerGetsTheCorner) {
    // (0,0), (3,0), (0,3) at w = 1 against x ≤ w then y ≤ w.
    // Right: (3,0) has wec −2; edge (0,0)→(3,0) is cut at α = 1/3 → (1, 0); edge (3,0)→(0,3)
    // from (0,3) (wec 1) with α = 1/3 → (1, 2). Polygon (0,0), (1,0), (1,2), (0,3).
    // Top: (1,2)→ cut from (1,0) with α = 1/2 → (1, 1); (0,3) cut from (0,0), α = 1/3 → (0, 1).
    // Result (0,0), (1,0), (1,1), (0,1): the corner of the volume is a vertex.
    // The varying is x + 10·y, linear, so it must be exact at every clip point.
    const std::vector<ClipVertex> tri = {cv(0, 0, 0, 1, {0}), cv(3, 0, 0, 1, {3}),
                                         cv(0, 3, 0, 1, {30})};
    const ClippedPolygon out = clip(tri, 1);
    ASSERT_EQ(out.size, 4);
    const float want[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int i = 0; i < 4; ++i) {
        expect_position(out.v[std::size_t(i)], want[i][0], want[i][1], 0, 1);
        EXPECT_FLOAT_EQ(out.v[std::size_t(i)].v[0], want[i][0] + 10 * want[i][1]);
    }
}

TEST(Clip, VaryingsAreLinearInClipSpace) {
    // V0 = (0, 0, 0, 1) inside, V1 = (4, 0, 0, 2) outside the right plane (x/w = 2):
    // wec_R = 1 and −2, α = 1/3 from V0 → (4/3, 0, 0, 4/3) (x/w = 1), varying 0 + 6/3 = 2 — the
    // perspective-correct value (linear in clip space, not in NDC, where it would be 3).
    const std::vector<ClipVertex> tri = {cv(0, 0, 0, 1, {0, 5}), cv(4, 0, 0, 2, {6, 5}),
                                         cv(0, 0.5f, 0, 1, {0, 5})};
    const ClippedPolygon out = clip(tri, 2);
    ASSERT_EQ(out.size, 4);
    expect_position(out.v[1], 4.0f / 3, 0, 0, 4.0f / 3);
    EXPECT_FLOAT_EQ(out.v[1].v[0], 2);
    EXPECT_EQ(out.v[1].v[1], 5);        // a constant varying stays exactly constant
    EXPECT_EQ(out.v[1].x, out.v[1].w);  // snapped exactly onto x = w
    // Edge V1→V2 from V2: wec_R(V2) = 1, wec_R(V1) = −2, α = 1/3 →
    // (4/3, 1/3, 0, 4/3), varying 2.
    expect_position(out.v[2], 4.0f / 3, 1.0f / 3, 0, 4.0f / 3);
    EXPECT_FLOAT_EQ(out.v[2].v[0], 2);
    // Only the first `varyings` floats are interpolated.
    const ClippedPolygon one = clip(tri, 1);
    EXPECT_EQ(one.v[1].v[1], 0);
}

// A triangle through gluPerspective(60°, 1, 0.1, 100): one vertex in front, one almost in the eye
// plane (w ≈ 0) and one behind the eye (w < 0). The clipped points lie on or in front of the
// near plane (w ≥ n), inside everything, and divide to finite NDC in [−1, 1].
TEST(Clip, StressNearZeroAndNegativeWThroughARealProjection) {
    Mat4 proj;
    ASSERT_TRUE(perspective_matrix(60, 1, 0.1, 100, proj));
    auto project = [&](double x, double y, double z) {
        const Vec3 p{x, y, z};
        return cv(float(proj(0, 0) * p.x + proj(0, 2) * p.z),
                  float(proj(1, 1) * p.y + proj(1, 2) * p.z), float(proj(2, 2) * p.z + proj(2, 3)),
                  float(-p.z));
    };
    const std::vector<std::vector<ClipVertex>> cases = {
        {project(0, 0, -5), project(0.3, 0.2, -1e-7), project(1, -1, 3)},
        {project(-1, 0.5, -2), project(0.1, 0.1, 1e-9), project(0.5, -0.5, -0.5)},
        {project(0, 0, -1), project(2, 0, 0), project(0, 2, 5)},
        {project(0.01, 0.01, -50), project(-0.01, 0.02, 50), project(0.02, -0.01, 0)},
    };
    for (const auto& tri : cases) {
        const ClippedPolygon out = clip(tri);
        ASSERT_GE(out.size, 3);
        expect_no_consecutive_duplicates(out);
        for (int i = 0; i < out.size; ++i) {
            const ClipVertex& p = out.v[std::size_t(i)];
            expect_inside(p, 0);
            EXPECT_GE(p.w, 0.1f * (1 - 1e-4f));
            for (float ndc : {p.x / p.w, p.y / p.w, p.z / p.w}) {
                EXPECT_TRUE(std::isfinite(ndc));
                EXPECT_LE(std::abs(ndc), 1.0f);
            }
        }
    }
}

// A triangle wholly behind the eye is outside; one crossing w = 0 keeps only its front part.
TEST(Clip, StressBehindTheEyeInClipSpace) {
    EXPECT_EQ(clip({cv(0, 0, 0, -1), cv(0.5f, 0, 0, -2), cv(0, 0.5f, 0, -1)}).size, 0);
    const ClippedPolygon out = clip({cv(0, 0, 0, 1), cv(0.2f, 0, 0, 1e-7f), cv(0, 0.2f, 0, -1)});
    ASSERT_GE(out.size, 3);
    for (int i = 0; i < out.size; ++i) expect_inside(out.v[std::size_t(i)], 0);
}

// Two triangles sharing the edge PQ, walked in opposite directions and with different masks,
// must put bit-identical clip points on PQ. Points of the shared edge are recognised by varying
// 1, which is 0 on P and Q and 1 on the third vertices R and S (so it is exactly 0 only on PQ).
std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t>> edge_points(
    const ClippedPolygon& out) {
    std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t>> s;
    for (int i = 0; i < out.size; ++i) {
        const ClipVertex& p = out.v[std::size_t(i)];
        if (p.v[1] == 0)
            s.insert({std::bit_cast<std::uint32_t>(p.x), std::bit_cast<std::uint32_t>(p.y),
                      std::bit_cast<std::uint32_t>(p.z), std::bit_cast<std::uint32_t>(p.w)});
    }
    return s;
}

TEST(Clip, SharedEdgesClipToBitIdenticalPoints) {
    // Hand-made: P inside, Q beyond the right plane; R inside (mask: right), S beyond the top
    // too (mask: right | top).
    const ClipVertex p = cv(0.1f, 0.3f, 0.2f, 1, {7, 0}), q = cv(2.7f, -0.4f, 0.1f, 1.3f, {9, 0});
    const ClipVertex r = cv(-0.5f, -0.9f, 0, 1, {0, 1}), s = cv(1.1f, 3.3f, 0.3f, 1.1f, {0, 1});
    const ClippedPolygon a = clip({p, q, r}, 2), b = clip({q, p, s}, 2);
    const auto ea = edge_points(a), eb = edge_points(b);
    EXPECT_EQ(ea.size(), 2u);  // P and the clip point on the right plane
    EXPECT_EQ(ea, eb);

    std::mt19937 rng(2024);
    std::uniform_real_distribution<float> u(-2.5f, 2.5f), uw(0.2f, 2);
    int compared = 0;
    for (int k = 0; k < 3000; ++k) {
        auto random_vertex = [&](float tag) {
            return cv(u(rng), u(rng), u(rng), uw(rng), {u(rng), tag});
        };
        const ClipVertex p1 = random_vertex(0), q1 = random_vertex(0);
        const ClipVertex r1 = random_vertex(1), s1 = random_vertex(1);
        const ClippedPolygon ta = clip({p1, q1, r1}, 2), tb = clip({q1, p1, s1}, 2);
        if (ta.size == 0 || tb.size == 0) continue;
        ++compared;
        ASSERT_EQ(edge_points(ta), edge_points(tb)) << "pair " << k;
    }
    EXPECT_GT(compared, 500);
}

TEST(Clip, StressRandomTrianglesNeverGiveNaNOrOutsidePoints) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> u(-3, 3);
    std::uniform_int_distribution<int> pick(0, 9);
    auto random_w = [&]() -> float {
        switch (pick(rng)) {
            case 0:
                return 1e-7f * u(rng);  // w ≈ 0 on either side
            case 1:
                return 0;
            case 2:
                return -std::abs(u(rng));  // behind the eye
            default:
                return u(rng);
        }
    };
    int nonempty = 0, unchanged = 0;
    for (int k = 0; k < 5000; ++k) {
        std::vector<ClipVertex> tri;
        for (int i = 0; i < 3; ++i)
            tri.push_back(cv(u(rng), u(rng), u(rng), random_w(), {u(rng), u(rng), u(rng)}));
        const std::uint8_t all = outcode(tri[0]) & outcode(tri[1]) & outcode(tri[2]);
        const ClippedPolygon out = clip(tri, 3);
        if (all != 0) {
            ASSERT_EQ(out.size, 0) << "trivially rejected triangle " << k;
        }
        ASSERT_TRUE(out.size == 0 || (out.size >= 3 && out.size <= kMaxClippedVertices));
        if (out.size > 0) ++nonempty;
        if (union_outcode(tri) == 0) {
            ++unchanged;
            ASSERT_EQ(out.size, 3);
        }
        for (int i = 0; i < out.size; ++i) expect_inside(out.v[std::size_t(i)], 3);
        expect_no_consecutive_duplicates(out);
    }
    EXPECT_GT(nonempty, 500);
    EXPECT_GT(unchanged, 0);
    // Quads too (the GL quad and polygon paths hand 4 vertices over).
    for (int k = 0; k < 2000; ++k) {
        std::vector<ClipVertex> quad;
        const float w = 0.5f + std::abs(u(rng));
        for (int i = 0; i < 4; ++i) {
            const double a = 1.5707963 * i + 0.2 * u(rng);
            quad.push_back(cv(float(2.5 * std::cos(a)), float(2.5 * std::sin(a)), u(rng), w));
        }
        const ClippedPolygon out = clip(quad);
        ASSERT_LE(out.size, kMaxClippedVertices);
        for (int i = 0; i < out.size; ++i) expect_inside(out.v[std::size_t(i)], 0);
    }
}

// The direction matters in float arithmetic: interpolating the same crossing from the other
// end (Q + (1 − α)(P − Q) instead of P + α(Q − P)) changes the bits on many random edges, so a
// float clipper following each polygon's walking direction would crack shared edges, and the
// bit-identity test above can fail. (The clipper evaluates in double and rounds once, which
// makes such differences rare; always starting from the inside end removes them.)
TEST(Clip, InterpolatingFromTheOtherEndChangesTheBits) {
    std::mt19937 rng(77);
    std::uniform_real_distribution<float> u(-2.5f, 2.5f);
    int differ = 0;
    for (int k = 0; k < 1000; ++k) {
        const float p = u(rng), q = u(rng);
        const float dp = std::abs(u(rng)) + 0.1f, dq = -std::abs(u(rng)) - 0.1f;
        const float alpha = dp / (dp - dq);
        const float forward = p + alpha * (q - p);
        const float backward = q + (1 - alpha) * (p - q);
        differ += forward != backward;
    }
    EXPECT_GT(differ, 10);
}

// The apex (0, 0, 0, 0) of the clip volume is inside every plane but has no NDC position;
// every point λ·V of an edge from V towards it divides to V's NDC, so a triangle with a vertex
// there is the segment between the other two in NDC: nothing to fill, and no w = 0 output.
TEST(Clip, AVertexAtTheApexIsDropped) {
    EXPECT_EQ(clip({cv(0, 0, 0, 0), cv(0.5f, 0, 0, 1), cv(2, 1, 0, 1)}).size, 0);
    const ClippedPolygon out =
        clip({cv(0, 0, 0, 0), cv(0.5f, 0, 0, 1), cv(2, 1, 0, 1), cv(0, 0.5f, 0, 1)});
    ASSERT_EQ(out.size, 4);  // (0.5, 0), the cut (1, 1/3), the cut (1, 0.75), (0, 0.5)
    for (int i = 0; i < out.size; ++i) EXPECT_GT(out.v[std::size_t(i)].w, 0);
    expect_position(out.v[1], 1, 1.0f / 3, 0, 1);
    expect_position(out.v[2], 1, 0.75f, 0, 1);
    // The line from a to −a leaves every plane at α = 1/2, at the apex: all of it that is
    // inside divides to a's NDC position, a single point.
    ClipVertex a = cv(0.5f, 0, 0, 1), b = cv(-0.5f, 0, 0, -1);
    EXPECT_FALSE(clip_line(a, b, 0));
}

TEST(Clip, NonFiniteOrTooSmallInputGivesNothing) {
    EXPECT_EQ(clip({cv(0, 0, 0, 1), cv(NAN, 0, 0, 1), cv(0, 0.5f, 0, 1)}).size, 0);
    EXPECT_EQ(clip({cv(0, 0, 0, 1), cv(INFINITY, 0, 0, 1), cv(0, 0.5f, 0, 1)}).size, 0);
    EXPECT_EQ(clip({cv(0, 0, 0, 1), cv(5, 0, 0, 1)}).size, 0);
}

// ---- lines ----

TEST(ClipLine, TrivialAcceptAndReject) {
    ClipVertex a = cv(-0.5f, 0.2f, 0, 1, {1}), b = cv(0.5f, -0.2f, 0.3f, 1, {2});
    const ClipVertex a0 = a, b0 = b;
    EXPECT_TRUE(clip_line(a, b, 1));
    EXPECT_TRUE(bit_equal(a, a0));
    EXPECT_TRUE(bit_equal(b, b0));
    ClipVertex c = cv(2, 0, 0, 1), d = cv(3, 5, 0, 1);  // both beyond x = w
    EXPECT_FALSE(clip_line(c, d, 0));
    ClipVertex e = cv(0, 0, 0, -1), f = cv(0.2f, 0, 0, -2);  // both behind the eye
    EXPECT_FALSE(clip_line(e, f, 0));
}

TEST(ClipLine, AlphaClippingBothEnds) {
    // a = (−2, 0, 0, 1), b = (2, 0, 0, 1): left plane wec(a) = −1, wec(b) = 3 → α = −1/(−1−3) = 1/4
    // from a: (−1, 0, 0, 1); right plane from b likewise 1/4: (1, 0, 0, 1). Varying 0 → 8 gives
    // 2 and 6.
    ClipVertex a = cv(-2, 0, 0, 1, {0}), b = cv(2, 0, 0, 1, {8});
    ASSERT_TRUE(clip_line(a, b, 1));
    expect_position(a, -1, 0, 0, 1);
    expect_position(b, 1, 0, 0, 1);
    EXPECT_FLOAT_EQ(a.v[0], 2);
    EXPECT_FLOAT_EQ(b.v[0], 6);
    // In perspective: a = (0, 0, 0, 1), b = (3, 0, 0, 2): right plane wec 1 and −1, α = 1/2 from
    // b → (1.5, 0, 0, 1.5).
    ClipVertex c = cv(0, 0, 0, 1, {0}), d = cv(3, 0, 0, 2, {4});
    ASSERT_TRUE(clip_line(c, d, 1));
    expect_position(c, 0, 0, 0, 1);
    expect_position(d, 1.5f, 0, 0, 1.5f);
    EXPECT_FLOAT_EQ(d.v[0], 2);
}

TEST(ClipLine, DiagonalPastTheCornerIsRejectedByAlpha) {
    // a is left only, b top only: no common outcode bit, yet the segment passes outside the
    // corner (−1, 1): it enters x ≥ −w at α = 0.4 from a and leaves y ≤ w at α = 1/3 from a
    // (2/3 from b); 0.4 + 2/3 ≥ 1 → nothing.
    ClipVertex a = cv(-2, 0.5f, 0, 1), b = cv(0.5f, 2, 0, 1);
    EXPECT_EQ(outcode(a) & outcode(b), 0);
    EXPECT_FALSE(clip_line(a, b, 0));
    // Exactly through the corner: a single point is no segment.
    ClipVertex c = cv(-2, 0, 0, 1), d = cv(0, 2, 0, 1);
    EXPECT_FALSE(clip_line(c, d, 0));
}

TEST(ClipLine, StressBehindTheEyeEndsOnTheNearPlane) {
    Mat4 proj;
    ASSERT_TRUE(frustum_matrix(-0.1, 0.1, -0.1, 0.1, 0.1, 100, proj));
    auto project = [&](double x, double y, double z) {
        return cv(float(proj(0, 0) * x + proj(0, 2) * z), float(proj(1, 1) * y + proj(1, 2) * z),
                  float(proj(2, 2) * z + proj(2, 3)), float(-z));
    };
    ClipVertex a = project(0, 0, -5), b = project(0.05, 0, 5);  // b behind the eye
    ASSERT_TRUE(clip_line(a, b, 0));
    EXPECT_EQ(b.z, -b.w);           // exactly on the near plane, w + z = 0
    EXPECT_NEAR(b.w, 0.1f, 1e-5f);  // z_eye = −n there
    expect_inside(b, 0);
}

TEST(ClipLine, SwappingTheEndsSwapsTheResultBitForBit) {
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> u(-3, 3);
    int kept = 0;
    for (int k = 0; k < 3000; ++k) {
        const ClipVertex a0 = cv(u(rng), u(rng), u(rng), u(rng), {u(rng)});
        const ClipVertex b0 = cv(u(rng), u(rng), u(rng), u(rng), {u(rng)});
        ClipVertex a = a0, b = b0, c = b0, d = a0;
        const bool ab = clip_line(a, b, 1), dc = clip_line(c, d, 1);
        ASSERT_EQ(ab, dc);
        if (!ab) continue;
        ++kept;
        ASSERT_TRUE(bit_equal(a, d) && bit_equal(b, c)) << k;
        ASSERT_EQ(a.v[0], d.v[0]);
        expect_inside(a, 1);
        expect_inside(b, 1);
    }
    EXPECT_GT(kept, 100);
}

// The homogeneous clipper at w = 1, z = 0 is the 2D clipper against [−1, 1]²: the two
// implementations must agree on random segments and triangles.
TEST(ClipLine, AgreesWithTheTwoDimensionalClipper) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-3, 3);
    for (int k = 0; k < 2000; ++k) {
        const float x1 = u(rng), y1 = u(rng), x2 = u(rng), y2 = u(rng);
        ClipVertex a = cv(x1, y1, 0, 1), b = cv(x2, y2, 0, 1);
        const bool kept = clip_line(a, b, 0);
        const auto s = clip2d::clip_line({x1, y1}, {x2, y2}, clip2d::Window{});
        // 2D keeps corner-touching single points; those are measure zero here
        ASSERT_EQ(kept, s.has_value()) << k;
        if (!kept) continue;
        EXPECT_NEAR(a.x, s->p1.x, 1e-6);
        EXPECT_NEAR(a.y, s->p1.y, 1e-6);
        EXPECT_NEAR(b.x, s->p2.x, 1e-6);
        EXPECT_NEAR(b.y, s->p2.y, 1e-6);
    }
    for (int k = 0; k < 2000; ++k) {
        std::vector<ClipVertex> tri;
        std::vector<clip2d::Vec2> tri2;
        for (int i = 0; i < 3; ++i) {
            const float x = u(rng), y = u(rng);
            tri.push_back(cv(x, y, 0, 1));
            tri2.push_back({x, y});
        }
        const ClippedPolygon out = clip(tri);
        const std::vector<clip2d::Vec2> out2 = clip2d::clip_polygon(tri2, clip2d::Window{});
        // Each pass rounds its new points to float and the next pass starts from them, so an
        // edge meeting a plane at a grazing angle carries a few float ulps of error onward.
        ASSERT_EQ(std::size_t(out.size), out2.size()) << k;
        for (int i = 0; i < out.size; ++i) {
            EXPECT_NEAR(out.v[std::size_t(i)].x, out2[std::size_t(i)].x, 1e-5);
            EXPECT_NEAR(out.v[std::size_t(i)].y, out2[std::size_t(i)].y, 1e-5);
        }
    }
}

}  // namespace
}  // namespace imgtool::render::raster
