// Checkers for the tessellation tests (tessellate_test.cpp): well-formed meshes, winding about
// the vertex normals, watertightness, sample points on triangles, polygon triangulations, the
// quadric's distance by Newton projection, a gluLookAt/gluPerspective camera, and the plane's
// coverage of the view and its T-junctions.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>
#include <vector>

#include "render/scene/polygon.hpp"
#include "render/scene/tessellate.hpp"

namespace imgtool::render::tess_test {

// ---- mesh checkers ----

inline Vec3 facet(const TriangleMesh& m, std::size_t t) {
    const Vec3& a = m.positions[m.indices[3 * t]];
    return cross(m.positions[m.indices[3 * t + 1]] - a, m.positions[m.indices[3 * t + 2]] - a);
}

inline void expect_well_formed(const TriangleMesh& m) {
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.uv.size(), m.positions.size());
    ASSERT_EQ(m.indices.size() % 3, 0u);
    for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        ASSERT_TRUE(std::isfinite(m.positions[v].x + m.positions[v].y + m.positions[v].z));
        ASSERT_NEAR(length(m.normals[v]), 1.0, 1e-12) << "vertex " << v;
    }
}

// Triangles whose facet turns clockwise about their vertex normals.
inline std::size_t clockwise_triangles(const TriangleMesh& m) {
    std::size_t bad = 0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const Vec3 n = m.normals[m.indices[3 * t]] + m.normals[m.indices[3 * t + 1]] + m.normals[m.indices[3 * t + 2]];
        bad += !(dot(facet(m, t), n) > 0);
    }
    return bad;
}

// Closed and consistently oriented: every directed edge a → b appears once and b → a once.
// With by_position, vertices at bit-identical positions count as one (texture seams, faces).
inline bool watertight(const TriangleMesh& m, bool by_position) {
    std::vector<std::uint32_t> id(m.positions.size());
    std::map<std::tuple<double, double, double>, std::uint32_t> first;
    for (std::uint32_t v = 0; v < m.positions.size(); ++v) {
        const Vec3& p = m.positions[v];
        id[v] = by_position ? first.try_emplace({p.x, p.y, p.z}, v).first->second : v;
    }
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> count;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        for (int e = 0; e < 3; ++e) ++count[{id[m.indices[3 * t + e]], id[m.indices[3 * t + (e + 1) % 3]]}];
    if (count.empty()) return false;
    for (const auto& [edge, c] : count) {
        auto back = count.find({edge.second, edge.first});
        if (c != 1 || back == count.end() || back->second != 1) return false;
    }
    return true;
}

inline double area(const TriangleMesh& m) {
    double a = 0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) a += 0.5 * length(facet(m, t));
    return a;
}

// Barycentric sample points of every triangle: vertices, edge midpoints, centroid and a
// 6 × 6 lattice in between.
template <class Fn>
void for_each_sample(const TriangleMesh& m, Fn&& fn) {
    constexpr int k = 6;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const Vec3& a = m.positions[m.indices[3 * t]];
        const Vec3& b = m.positions[m.indices[3 * t + 1]];
        const Vec3& c = m.positions[m.indices[3 * t + 2]];
        fn((a + b + c) / 3.0);
        for (int i = 0; i <= k; ++i)
            for (int j = 0; i + j <= k; ++j) fn(a + (b - a) * (double(i) / k) + (c - a) * (double(j) / k));
    }
}

// ---- polygons ----

inline Polygon make_polygon(const std::vector<Vec3>& v) {
    Polygon p{};
    p.vertices = v;
    p.material = 1;
    EXPECT_TRUE(prepare_polygon(p));
    return p;
}

// A rigid motion that takes the xy-plane into a tilted plane (so no axis is special).
inline std::vector<Vec3> tilted(const std::vector<std::array<double, 2>>& xy) {
    const Mat4 m = Mat4::translate({0.3, -2, 5}) * Mat4::rotate({1, 2, 0.5}, 0.7);
    std::vector<Vec3> out;
    for (auto [x, y] : xy) out.push_back(m.point({x, y, 0}));
    return out;
}

// Area by Newell's vector (the polygon's true area), and whether a point of the polygon's
// plane lies inside it (the shared crossing test, in the dropped-axis projection).
inline double polygon_area(const Polygon& p) {
    Vec3 n{0};
    for (std::size_t i = 0; i < p.vertices.size(); ++i) n += cross(p.vertices[i], p.vertices[(i + 1) % p.vertices.size()]);
    return 0.5 * length(n);
}
inline bool inside(const Polygon& p, const Vec3& q) {
    const int a = (p.drop + 1) % 3, b = (p.drop + 2) % 3;
    std::vector<double> xy;
    for (const Vec3& v : p.vertices) xy.insert(xy.end(), {v[a], v[b]});
    return point_in_polygon(xy, q[a], q[b]);
}

// n − 2 triangles of positive area, counter-clockwise about the normal, inside the polygon
// (interior sample points), with the polygon's area: together, a triangulation.
inline ::testing::AssertionResult is_triangulation(const Polygon& p, const TriangleMesh& m) {
    const std::size_t n = p.vertices.size();
    if (m.triangle_count() != n - 2) return ::testing::AssertionFailure() << m.triangle_count() << " triangles for " << n << " vertices";
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const Vec3 f = facet(m, t);
        if (!(dot(f, p.normal) > 0)) return ::testing::AssertionFailure() << "triangle " << t << " not counter-clockwise";
        const Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        for (auto [wa, wb] : {std::pair{1 / 3.0, 1 / 3.0}, {0.8, 0.1}, {0.1, 0.8}, {0.1, 0.1}})
            if (!inside(p, a * wa + b * wb + c * (1 - wa - wb)))
                return ::testing::AssertionFailure() << "triangle " << t << " leaves the polygon";
    }
    const double want = polygon_area(p), got = area(m);
    if (std::abs(got - want) > 1e-9 * want) return ::testing::AssertionFailure() << "area " << got << " vs " << want;
    for (std::size_t v = 0; v < m.positions.size(); ++v)
        if (length(m.normals[v] - p.normal) > 0) return ::testing::AssertionFailure() << "normal of vertex " << v;
    return ::testing::AssertionSuccess();
}

inline std::vector<std::array<double, 2>> star(int points, double r_out, double r_in) {
    std::vector<std::array<double, 2>> v;
    for (int i = 0; i < 2 * points; ++i) {
        const double a = std::numbers::pi * i / points, r = i % 2 ? r_in : r_out;
        v.push_back({r * std::cos(a), r * std::sin(a)});
    }
    return v;
}

// ---- quadrics ----

inline double eval(const Quadric& q, const Vec3& p) {
    const double* c = q.q;
    return c[0] * p.x * p.x + c[1] * p.y * p.y + c[2] * p.z * p.z + c[3] * p.x * p.y + c[4] * p.y * p.z +
           c[5] * p.x * p.z + c[6] * p.x + c[7] * p.y + c[8] * p.z + c[9];
}
inline Vec3 grad(const Quadric& q, const Vec3& p) {
    const double* c = q.q;
    return {2 * c[0] * p.x + c[3] * p.y + c[5] * p.z + c[6], c[3] * p.x + 2 * c[1] * p.y + c[4] * p.z + c[7],
            c[5] * p.x + c[4] * p.y + 2 * c[2] * p.z + c[8]};
}
// Upper bound of the distance from p to the surface: the length of the Newton path along ∇F
// to a point where F = 0.
inline double distance_bound(const Quadric& q, Vec3 p) {
    const Vec3 start = p;
    if (eval(q, p) == 0) return 0;  // on the surface (a cone's apex, where ∇F = 0)
    double path = 0;
    for (int i = 0; i < 60; ++i) {
        const Vec3 g = grad(q, p);
        const double f = eval(q, p), gg = dot(g, g);
        if (!(gg > 0)) return INFINITY;
        const Vec3 step = g * (f / gg);
        path += length(step);
        p -= step;
        if (length(step) < 1e-15 * (1 + length(start))) break;
    }
    return std::abs(eval(q, p)) / length(grad(q, p)) < 1e-12 * (1 + length(p)) ? path : INFINITY;
}

// Ellipsoid with semi-axes `s`, rotated by `r`, centred at c: (P − c)ᵀ A (P − c) = 1 with
// A = R·diag(1/s²)·Rᵀ, expanded into the ten coefficients.
inline Quadric ellipsoid(Vec3 c, Vec3 s, const Mat4& r, Aabb clip = Aabb{Vec3(-INFINITY), Vec3(INFINITY)}) {
    double a[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            a[i][j] = 0;
            for (int k = 0; k < 3; ++k) a[i][j] += r(i, k) * r(j, k) / (s[k] * s[k]);
        }
    const Vec3 ac{a[0][0] * c.x + a[0][1] * c.y + a[0][2] * c.z, a[1][0] * c.x + a[1][1] * c.y + a[1][2] * c.z,
                  a[2][0] * c.x + a[2][1] * c.y + a[2][2] * c.z};
    return Quadric{{a[0][0], a[1][1], a[2][2], 2 * a[0][1], 2 * a[1][2], 2 * a[0][2], -2 * ac.x, -2 * ac.y, -2 * ac.z,
                    dot(c, ac) - 1},
                   clip, 3};
}

// A camera view for the unbounded shapes: gluLookAt and gluPerspective, written out here.
struct TestCamera {
    Vec3 eye, forward, right, up;
    double tan_half, aspect, near, far;
    TessellationView view;
};
inline TestCamera camera(Vec3 eye, Vec3 at, double fov_deg = 50, double far_distance = 100) {
    TestCamera c;
    c.eye = eye;
    c.forward = normalize(at - eye);
    c.right = normalize(cross(c.forward, {0, 1, 0}));
    c.up = cross(c.right, c.forward);
    c.tan_half = std::tan(fov_deg * std::numbers::pi / 360);
    c.aspect = 4.0 / 3;
    c.near = 0.1;
    c.far = std::max(200.0, 2 * far_distance);  // the projection's far plane
    Mat4 v, p;
    const Vec3 rows[3] = {c.right, c.up, -c.forward};
    for (int r = 0; r < 3; ++r) {
        v(r, 0) = rows[r].x; v(r, 1) = rows[r].y; v(r, 2) = rows[r].z; v(r, 3) = -dot(rows[r], eye);
    }
    p = Mat4{};
    p(0, 0) = 1 / (c.tan_half * c.aspect);
    p(1, 1) = 1 / c.tan_half;
    p(2, 2) = -(c.far + c.near) / (c.far - c.near);
    p(2, 3) = -2 * c.far * c.near / (c.far - c.near);
    p(3, 2) = -1;
    p(3, 3) = 0;
    c.view.eye = eye;
    c.view.world_to_clip = p * v;
    c.view.far_distance = far_distance;
    return c;
}

inline void expect_on_quadric(const Quadric& q, const TriangleMesh& m) {
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const Vec3& p = m.positions[v];
        const Vec3 g = grad(q, p);
        // |F|/|∇F| is the distance to first order; ~1e-16·|P|² of F is rounding.
        ASSERT_LT(std::abs(eval(q, p)) / length(g), 1e-10 * std::max(1.0, length(p))) << "vertex " << v;
        ASSERT_LT(length(m.normals[v] - normalize(g)), 1e-9) << "vertex " << v;
        for (int k = 0; k < 3; ++k) {
            ASSERT_GE(p[k], q.clip.lo[k]);
            ASSERT_LE(p[k], q.clip.hi[k]);
        }
    }
}

inline double measured_error(const Quadric& q, const TriangleMesh& m) {
    double worst = 0;
    for_each_sample(m, [&](const Vec3& p) { worst = std::max(worst, distance_bound(q, p)); });
    return worst;
}

// ---- planes ----

// Plane coordinates (x, z) of y = 0 points; barycentric containment with a small tolerance.
inline bool covered(const TriangleMesh& m, double x, double z) {
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const Vec3 &a = m.positions[m.indices[3 * t]], &b = m.positions[m.indices[3 * t + 1]], &c = m.positions[m.indices[3 * t + 2]];
        const double d = (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x);
        const double l1 = ((x - a.x) * (c.z - a.z) - (z - a.z) * (c.x - a.x)) / d;
        const double l2 = ((b.x - a.x) * (z - a.z) - (b.z - a.z) * (x - a.x)) / d;
        if (l1 >= -1e-9 && l2 >= -1e-9 && l1 + l2 <= 1 + 1e-9) return true;
    }
    return false;
}

// Every ground point seen through a 32 × 24 lattice of the image (and within far_distance).
inline std::size_t uncovered_visible_points(const TriangleMesh& m, const TestCamera& c) {
    std::size_t missing = 0, seen = 0;
    for (int iy = 0; iy <= 24; ++iy)
        for (int ix = 0; ix <= 32; ++ix) {
            const double x = -1 + ix / 16.0, y = -1 + iy / 12.0;
            const Vec3 d = c.forward + c.right * (x * c.tan_half * c.aspect) + c.up * (y * c.tan_half);
            if (!(d.y < 0)) continue;
            const double t = -c.eye.y / d.y;
            const Vec3 p = c.eye + d * t;
            // d·forward = 1, so t is the depth: seen between the near and far planes.
            if (length(p - c.eye) >= c.view.far_distance * 0.999 || t <= c.near || t >= c.far) continue;
            ++seen;
            missing += !covered(m, p.x, p.z);
        }
    EXPECT_GT(seen, 0u);
    return missing;
}

inline double longest_edge(const TriangleMesh& m, std::size_t t) {
    double l = 0;
    for (int e = 0; e < 3; ++e)
        l = std::max(l, length(m.positions[m.indices[3 * t + e]] - m.positions[m.indices[3 * t + (e + 1) % 3]]));
    return l;
}

// No T-junctions: an edge used by one triangle has uncovered plane on its other side.
inline std::size_t hanging_edges(const TriangleMesh& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> count;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        for (int e = 0; e < 3; ++e) {
            std::uint32_t a = m.indices[3 * t + e], b = m.indices[3 * t + (e + 1) % 3];
            ++count[{std::min(a, b), std::max(a, b)}];
        }
    std::size_t bad = 0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        for (int e = 0; e < 3; ++e) {
            std::uint32_t a = m.indices[3 * t + e], b = m.indices[3 * t + (e + 1) % 3];
            if (count[{std::min(a, b), std::max(a, b)}] != 1) continue;
            // Counter-clockwise about +y: the outside of edge a → b is to its right.
            const Vec3 pa = m.positions[a], pb = m.positions[b], mid = (pa + pb) * 0.5;
            const Vec3 out = normalize(cross(pb - pa, Vec3{0, 1, 0})) * (1e-6 * length(pb - pa));
            bad += covered(m, mid.x + out.x, mid.z + out.z);
        }
    return bad;
}

}  // namespace imgtool::render::tess_test
