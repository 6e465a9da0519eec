// tessellate_quadric (tessellate.hpp): marching tetrahedra over a rectilinear grid on the
// quadric's clip box (render/scene/tessellate_march.cpp), with vertices at the exact roots of F
// on the grid edges and a grid spacing refined until a certified per-triangle error bound meets
// the tolerance.
//
// Surface: F(P) = A x² + B y² + C z² + D xy + E yz + F xz + G x + H y + I z + J = 0, written
// about the domain's centre c as F(c + d) = F(c) + ∇F(c)·d + ½ dᵀ𝐇d with the constant Hessian
// 𝐇 = [[2A, D, F], [D, 2B, E], [F, E, 2C]]; normals ∇F/|∇F| as the ray tracer's (∇F = 2QP of
// render/ray/shapes/quadric.cpp), winding counter-clockwise about them.
//
// Domain: the clip box, cut to the quadric's own box when 𝐇 is definite (an ellipsoid
// F(c* + d) = F* + ½ dᵀ𝐇d, c* = −𝐇⁻¹∇F(0), spans |d_k| ≤ √(−2F*·(𝐇⁻¹)_kk)), and to the bounding
// box of the view frustum cut at far_distance when it is still unbounded. On such a view-cut
// domain the tolerance is max_error at the distance d0 of the nearest surface point found from
// the eye and max_error·d/d0 at distance d beyond (the same projected size), and the grid's
// spacing grows like √(d/d0) away from the eye's coordinates; elsewhere it is uniform.
//
// Grid: cells split into the six Kuhn tetrahedra 0 → e_a → e_a + e_b → e_a + e_b + e_c, which
// meet face to face across cells (no ambiguous cases). Every tetrahedron edge runs from a grid
// vertex v to v + (a nonzero 0/1 combination of the axes), so (v, combination) names it and
// neighbouring cells share the vertex on it: the mesh is closed where the surface is. Along an
// edge F is the quadratic φ(t) = F(A) + βt + γt² (γ = ½ eᵀ𝐇e, β = F(B) − F(A) − γ), whose single
// root in [0, 1] is solved exactly — the vertex lies on the surface and on its edge, so it stays
// inside the box and inside its tetrahedron, whose sign pattern then fixes the triangle's
// orientation combinatorially (no sliver can flip). A grid vertex with |F| ≤ 1e-12·diag·|∇F|
// counts as on the surface and is shared by all its edges, as is a root within
// 1e-11·(|c| + diag) of a grid vertex (below what world coordinates resolve); the triangles
// this collapses are left out. Cells where an interval bound excludes F = 0 are skipped in blocks.
//
// Error bound (per triangle, certified): for a quadratic F and P = Σλ_i V_i,
//   F(P) = Σλ_i F(V_i) − ½ Σ_{i<j} λ_iλ_j (V_i − V_j)ᵀ𝐇(V_i − V_j),  Σ_{i<j} λ_iλ_j ≤ 1/3,
// so |F| ≤ Φ = max|F(V_i)| + max_{i<j}|Q_ij|/6 on the triangle. ∇F is affine, so on the
// triangle |∇F| ≥ g = min_i ∇F(V_i)·n̂ (n̂ the unit mean of the three gradients), and it is
// ‖𝐇‖-Lipschitz, so |∇F| ≥ g − ‖𝐇‖s within s of the triangle: following the gradient reaches
// F = 0 within s = 2Φ / (g + √(g² − 2‖𝐇‖Φ)) (needs g > 0, g² ≥ 2‖𝐇‖Φ). Every point is also
// within L (the longest edge) of a vertex: error ≤ min(s, L). A priori, L ≤ the diagonal of a
// cell of edge h and |Q_ij| ≤ ‖𝐇‖L², so error ≲ ‖𝐇‖h²/(2|∇F|): h ∝ √(max_error·|∇F|/‖𝐇‖)
// (curvature κ ≤ ‖𝐇‖/|∇F|). The grid starts at 16 cells along the longest side (and at most
// half the feature size |∇F|/‖𝐇‖ at surface points found by Newton steps) and h is divided by
// √(bound/tolerance) until the bound holds on every triangle or the mesh reaches kMaxTriangles.
// Where the bound does not apply (g² < 2‖𝐇‖Φ: a grid still too coarse, or near a singular point
// such as a cone's apex, where ∇F = 0) the triangle's error is estimated instead, from Newton
// projections of its centroid and edge midpoints: there the tolerance is measured, not
// certified, and a uniform grid needs many cells (a cone with its apex in the box reaches the cap).
#include <algorithm>
#include <cmath>

#include "render/scene/detail/quadric_march.hpp"
#include "render/scene/tessellate.hpp"

namespace imgtool::render {

namespace {

constexpr std::size_t kMaxTriangles = 200000;
constexpr std::size_t kMaxAxisVertices = 1u << 20;  // vertex keys: (2²⁰)³ · 8 < 2⁶⁴

Aabb intersect_boxes(const Aabb& a, const Aabb& b) { return {vmax(a.lo, b.lo), vmin(a.hi, b.hi)}; }

// The quadric's own box when 𝐇 is definite (see the file comment); `empty` when it has no
// real points; unchanged (infinite) otherwise.
Aabb ellipsoid_box(const double* q, bool& empty) {
    empty = false;
    const detail::LocalQuadric l = detail::expand(q, Vec3{0});
    const double(&h)[3][3] = l.h;
    const double m1 = h[0][0], m2 = h[0][0] * h[1][1] - h[0][1] * h[1][0];
    const double det = h[0][0] * (h[1][1] * h[2][2] - h[1][2] * h[2][1]) -
                       h[0][1] * (h[1][0] * h[2][2] - h[1][2] * h[2][0]) +
                       h[0][2] * (h[1][0] * h[2][1] - h[1][1] * h[2][0]);
    const bool pos = m1 > 0 && m2 > 0 && det > 0, neg = m1 < 0 && m2 > 0 && det < 0;  // Sylvester
    Aabb all{Vec3(-INFINITY), Vec3(INFINITY)};
    if (!(pos || neg) || !std::isfinite(det)) return all;
    double inv[3][3];  // 𝐇⁻¹ by cofactors (symmetric)
    inv[0][0] = (h[1][1] * h[2][2] - h[1][2] * h[2][1]) / det;
    inv[1][1] = (h[0][0] * h[2][2] - h[0][2] * h[2][0]) / det;
    inv[2][2] = (h[0][0] * h[1][1] - h[0][1] * h[1][0]) / det;
    inv[0][1] = inv[1][0] = (h[0][2] * h[2][1] - h[0][1] * h[2][2]) / det;
    inv[0][2] = inv[2][0] = (h[0][1] * h[1][2] - h[0][2] * h[1][1]) / det;
    inv[1][2] = inv[2][1] = (h[0][2] * h[1][0] - h[0][0] * h[1][2]) / det;
    const Vec3 b = l.g0;  // ∇F(0)
    const Vec3 centre{-(inv[0][0] * b.x + inv[0][1] * b.y + inv[0][2] * b.z),
                      -(inv[1][0] * b.x + inv[1][1] * b.y + inv[1][2] * b.z),
                      -(inv[2][0] * b.x + inv[2][1] * b.y + inv[2][2] * b.z)};
    const double f_centre = detail::expand(q, centre).f0;
    Aabb out;
    for (int k = 0; k < 3; ++k) {
        const double r2 = -2 * f_centre * inv[k][k];
        if (!(r2 > 0)) { empty = true; return all; }  // no real point (or a single one)
        const double r = std::sqrt(r2) * 1.01 + 1e-300;  // margin: the surface stays inside
        out.lo[k] = centre[k] - r;
        out.hi[k] = centre[k] + r;
    }
    return out.finite() ? out : all;
}

// General 4×4 inverse by Gauss–Jordan elimination with partial pivoting; false when singular.
bool invert4(const Mat4& m, Mat4& out) {
    double a[4][8];
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) { a[r][c] = m(r, c); a[r][c + 4] = r == c; }
    for (int c = 0; c < 4; ++c) {
        int piv = c;
        for (int r = c + 1; r < 4; ++r) if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
        if (!(std::abs(a[piv][c]) > 0)) return false;
        std::swap(a[piv], a[c]);
        const double inv = 1 / a[c][c];
        for (double& v : a[c]) v *= inv;
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            const double f = a[r][c];
            for (int k = 0; k < 8; ++k) a[r][k] -= f * a[c][k];
        }
    }
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) out(r, c) = a[r][c + 4];
    return true;
}

// Bounding box of the view frustum cut at far_distance along the view axis: the 4 near
// corners and, on each corner edge, the point at that depth (or the projection's far corner
// when nearer). Falls back to the cube eye ± far_distance when the matrix is unusable.
Aabb frustum_box(const TessellationView& view) {
    const double far = view.far_distance;
    Aabb cube{view.eye - Vec3(far), view.eye + Vec3(far)};
    Mat4 inv;
    if (!invert4(view.world_to_clip, inv)) return cube;
    auto unproject = [&](double x, double y, double z, bool& ok) {
        double h[4];
        for (int r = 0; r < 4; ++r) h[r] = inv(r, 0) * x + inv(r, 1) * y + inv(r, 2) * z + inv(r, 3);
        ok = std::abs(h[3]) > 1e-300;
        return ok ? Vec3{h[0] / h[3], h[1] / h[3], h[2] / h[3]} : Vec3{0};
    };
    bool ok_n, ok_m;
    const Vec3 forward = normalize(unproject(0, 0, 0, ok_m) - unproject(0, 0, -1, ok_n));
    if (!ok_n || !ok_m || !(dot(forward, forward) > 0)) return cube;
    auto depth = [&](const Vec3& p) { return dot(p - view.eye, forward); };
    Aabb box;
    for (double x : {-1.0, 1.0}) {
        for (double y : {-1.0, 1.0}) {
            bool ok_f;
            const Vec3 n = unproject(x, y, -1, ok_n), m = unproject(x, y, 0, ok_m), f = unproject(x, y, 1, ok_f);
            const double dn = depth(n), dm = depth(m);
            if (!ok_n || !ok_m || !(dm > dn)) return cube;
            box.extend(n);
            if (ok_f && depth(f) > dn && depth(f) <= far) box.extend(f);
            else box.extend(n + (m - n) * ((far - dn) / (dm - dn)));
        }
    }
    return box.finite() ? box : cube;
}


// Points of the surface near `starts` by Newton steps along the gradient, P ← P − F·∇F/|∇F|²
// (each step at most the domain's diagonal), kept when they converge (inside the domain or
// near it: they only estimate sizes).
std::vector<Vec3> surface_points(const detail::LocalQuadric& f, double diag, const std::vector<Vec3>& starts) {
    std::vector<Vec3> found;
    for (Vec3 p : starts) {
        for (int i = 0; i < 60; ++i) {
            const Vec3 g = f.gradient(p);
            const double gg = dot(g, g), v = f.value(p);
            if (!(gg > 0)) break;
            Vec3 step = g * (v / gg);
            const double len = length(step);
            if (len > diag) step = step * (diag / len);
            p -= step;
            if (len <= 1e-12 * diag) break;
        }
        const double v = f.value(p);
        if (std::abs(v) <= 1e-9 * diag * length(f.gradient(p)) && length(p) <= 2 * diag) found.push_back(p);
    }
    return found;
}

// Vertex coordinates of one axis over [lo, hi]: steps of `step`, or, graded, steps
// step·√max(1, |x − e|/d0) growing away from the eye's coordinate e (so that the error, ∝ step²,
// grows like the tolerance, ∝ distance) up to `cap`. Empty when it would exceed
// kMaxAxisVertices.
std::vector<double> axis_coordinates(double lo, double hi, double step, bool graded, double e, double d0,
                                     double cap) {
    std::vector<double> x;
    if (!graded) {
        const double n = std::ceil((hi - lo) / step);
        if (!(n <= kMaxAxisVertices)) return x;
        const int cells = std::max(1, int(n));
        for (int i = 0; i < cells; ++i) x.push_back(lo + (hi - lo) * i / cells);
        x.push_back(hi);
        return x;
    }
    auto spacing = [&](double v) { return std::max(step, std::min(step * std::sqrt(std::max(1.0, std::abs(v - e) / d0)), cap)); };
    const double c = std::clamp(e, lo, hi);
    std::vector<double> down{c}, up{c};
    while (down.back() > lo && down.size() < kMaxAxisVertices) down.push_back(down.back() - spacing(down.back()));
    while (up.back() < hi && up.size() < kMaxAxisVertices) up.push_back(up.back() + spacing(up.back()));
    if (down.size() + up.size() > kMaxAxisVertices) return x;
    // End exactly on the faces; a last step shorter than a quarter of its neighbour is merged.
    auto close = [&](std::vector<double>& v, double end) {
        v.back() = end;
        if (v.size() > 2 && std::abs(v[v.size() - 1] - v[v.size() - 2]) < 0.25 * std::abs(v[v.size() - 2] - v[v.size() - 3]))
            v.erase(v.end() - 2);
    };
    if (c > lo) close(down, lo); else down.resize(1);
    if (c < hi) close(up, hi); else up.resize(1);
    x.assign(down.rbegin(), down.rend());
    x.insert(x.end(), up.begin() + 1, up.end());
    return x;
}

}  // namespace

TriangleMesh tessellate_quadric(const Quadric& q, double max_error, const TessellationView& view) {
    const TriangleMesh none{{}, {}, {}, {}, q.material};
    Aabb dom = q.clip;
    bool no_points = false;
    const Aabb own = ellipsoid_box(q.q, no_points);
    if (no_points) return none;
    dom = intersect_boxes(dom, own);
    const bool view_cut = !dom.empty() && !dom.finite();
    if (view_cut) dom = intersect_boxes(dom, frustum_box(view));
    const Vec3 ext = dom.extent();
    if (dom.empty() || !dom.finite() || !(ext.x > 0 && ext.y > 0 && ext.z > 0)) return none;

    detail::LocalQuadric f = detail::expand(q.q, dom.center());
    Vec3 lo = dom.lo - f.c, hi = dom.hi - f.c, eye = view.eye - f.c;
    // Anisotropic cells: |dᵀ𝐇d| ≤ Σ_k a_k d_k² with a_k = Σ_j |𝐇_kj|, so cells of edge
    // h_k = h·√(a_max/a_k) spend the error equally on the axes; a straight axis (a cylinder's)
    // gets long cells, at most 8 h so that per-vertex lighting still has vertices along it.
    double a[3], a_max = 0;
    for (int k = 0; k < 3; ++k) {
        a[k] = std::abs(f.h[k][0]) + std::abs(f.h[k][1]) + std::abs(f.h[k][2]);
        a_max = std::max(a_max, a[k]);
    }
    Vec3 ratio{1};
    for (int k = 0; k < 3; ++k) ratio[k] = a[k] * 64 > a_max ? std::sqrt(a_max / a[k]) : 8.0;
    // Start: 16 cells along the longest side, and at most half the feature size |∇F|/‖𝐇‖ (≤ the
    // smallest radius of curvature) at surface points found from the eye, the centre and the
    // corners, so that a thin shape in a large domain is not missed; graded cells stay below
    // that size too (far away the tolerance would allow cells that cut through the shape).
    std::vector<Vec3> starts{eye, Vec3{0}};
    for (int c = 0; c < 8; ++c) starts.push_back({c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z});
    const std::vector<Vec3> found = surface_points(f, length(ext), starts);
    double h = 0, d0 = INFINITY, half_feature = INFINITY;
    for (int k = 0; k < 3; ++k) h = std::max(h, ext[k] / ratio[k] / 16);
    const double diag = length(ext);
    Vec3 nearest{0};
    for (const Vec3& p : found) {
        const double r = f.h_norm > 0 ? 0.5 * length(f.gradient(p)) / f.h_norm : INFINITY;
        if (r > 1e-9 * diag) half_feature = std::min(half_feature, r);  // not at a singular point
        if (length(p - eye) < d0) { d0 = length(p - eye); nearest = p; }
    }
    h = std::min(h, half_feature);
    detail::Tolerance tol;
    tol.max_error = std::isfinite(max_error) && max_error > 0 ? max_error : 1e-300;
    tol.graded = view_cut && std::isfinite(d0) && d0 > 0;
    if (tol.graded) {
        // Expand about the surface point nearest the eye: the digits go where the tolerance is
        // smallest (about the far-off centre, F's terms there would be ~|d|² larger).
        f = detail::expand(q.q, f.c + nearest);
        lo = dom.lo - f.c;
        hi = dom.hi - f.c;
        eye = view.eye - f.c;
    }
    tol.eye = eye;
    tol.d0 = d0;

    // Over the triangle budget, a view-cut domain first gives up its far part (halving the reach
    // around the eye, down to 32·d0), then the grid coarsens.
    double reach = INFINITY;
    if (tol.graded) {
        reach = 0;
        for (int c = 0; c < 8; ++c)
            reach = std::max(reach, length(Vec3{c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z} - eye));
    }
    // The triangle cap follows the image (TessellationView::max_triangles): a tiny frame stops
    // refining (and aborts over-fine rounds) early.
    const std::size_t max_triangles = std::clamp<std::size_t>(view.max_triangles, 64, kMaxTriangles);
    detail::MarchResult best;
    bool have = false, capped = false;
    for (int iter = 0; iter < 24; ++iter) {
        detail::Grid grid;
        bool fits = true;
        for (int k = 0; k < 3; ++k) {
            const double a_lo = std::max(lo[k], eye[k] - reach), a_hi = std::min(hi[k], eye[k] + reach);
            if (!(a_lo < a_hi)) return have ? std::move(best.mesh) : none;
            grid.x[k] = axis_coordinates(a_lo, a_hi, h * ratio[k], tol.graded, eye[k], d0, half_feature * ratio[k]);
            fits = fits && !grid.x[k].empty();
        }
        if (!fits) {  // more vertices along an axis than the keys allow: coarser
            h *= 2;
            capped = true;
            continue;
        }
        detail::MarchResult r = detail::march(f, grid, tol, q.material, max_triangles);
        const std::size_t tris = r.mesh.triangle_count();
        const bool can_cut = tol.graded && reach > 32 * d0;
        if (r.aborted) {
            if (can_cut) {
                reach *= 0.5;
                continue;
            }
            h *= 1.25;  // aborted past the cap: the full count is unknown
            capped = true;
            continue;
        }
        best = std::move(r);
        have = true;
        if (best.worst <= 1 || capped || tris == 0) break;
        // Error ∝ h² and triangles ∝ 1/h²: refine to the tolerance, at most 4× per round (sampled
        // errors near a singular point fall more slowly) and not past the cap.
        const double want = std::min(std::sqrt(best.worst) * 1.05, 4.0);
        const double room = std::sqrt(double(max_triangles) / double(tris)) * 0.97;
        if (want > room && can_cut) {  // make room by cutting the far part
            reach *= 0.5;
            h /= want;
            continue;
        }
        const double factor = std::min(want, room);
        if (!(factor > 1.01)) break;
        h /= factor;
    }
    return have ? std::move(best.mesh) : none;
}

}  // namespace imgtool::render
