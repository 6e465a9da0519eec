// tessellate_plane (tessellate.hpp): the visible part of an unbounded plane as a restricted
// (2:1-balanced) quadtree of square cells, triangulated without T-junctions.
//
// Visible part: the plane's disc of radius √(far² − h_eye²) around the eye's foot point (the
// points within far_distance of the eye), as its circumscribed square, clipped in the plane by
// the six half-spaces of the clip volume, −w ≤ x, y, z ≤ w (OpenGL 2.1 §2.12), which are
// linear in the world point: (row3 ± row_i of world_to_clip) · (P, 1) ≥ 0. w ≥ |x| ≥ 0 there, so
// a plane behind the camera clips to nothing, and a camera looking along the plane gets the
// thin wedge it sees.
//
// Cell rule: a cell of edge a is split while a > s(X) for some point X of the cell, with
//   s(X) = min( max_error · |X − eye|,                               (a) projected size
//               min over lights i of max(h_i, r_i(X)/2) / 4 )         (b) light pools
// where h_i is light i's height above the plane (times its spread, tan(cutoff), for a narrow spot
// light: the radius of its pool) and r_i(X) the distance from X to its foot point: cells are
// ≤ h/4 within 2h of the foot and grow by 1/8 per unit of distance beyond.
// Both terms increase with the distance to a point, so their minimum over a cell is taken at the
// cell's nearest point to the eye's and the lights' foot points. The triangle count is capped at
// kMaxTriangles by relaxing (× √2) the view term first, then the light term.
//
// Crack-free triangulation: after the 2:1 balance (edge neighbours differ by ≤ one level) a
// leaf is two triangles, or, when a neighbour is finer, a fan from its centre through its corners
// and the midpoints of its finer sides. Vertices are keyed by integer quadtree coordinates, so
// neighbours share them exactly.
#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "render/scene/tessellate.hpp"

namespace imgtool::render {

namespace {

constexpr int kMaxLevel = 22;                // finest cell: root / 2²²
constexpr std::size_t kMaxTriangles = 20000;
constexpr std::size_t kMaxLeaves = kMaxTriangles / 2;  // each visible leaf makes ≥ 2 triangles

struct P2 { double x, y; };

// Sutherland–Hodgman against a·x + b·y + c ≥ 0.
std::vector<P2> clip_half_plane(const std::vector<P2>& poly, double a, double b, double c) {
    std::vector<P2> out;
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
        const P2& p = poly[i];
        const P2& q = poly[(i + 1) % n];
        const double fp = a * p.x + b * p.y + c, fq = a * q.x + b * q.y + c;
        if (fp >= 0) out.push_back(p);
        if ((fp >= 0) != (fq >= 0)) {
            const double t = fp / (fp - fq);
            out.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
        }
    }
    return out;
}

// Distance from point q to the rectangle [x0, x1] × [y0, y1] (0 inside).
double rect_distance(P2 q, double x0, double y0, double x1, double y1) {
    const double dx = std::max({x0 - q.x, 0.0, q.x - x1}), dy = std::max({y0 - q.y, 0.0, q.y - y1});
    return std::hypot(dx, dy);
}

std::uint64_t cell_key(int level, std::uint64_t i, std::uint64_t j) {
    return (std::uint64_t(level) << 56) | (i << 28) | j;
}

struct Quadtree {
    // Inputs: the visible polygon (counter-clockwise), the root square, the size field.
    std::vector<P2> visible;
    double lx = 0, ly = 0, hx = 0, hy = 0;  // its bounding box
    double x0 = 0, y0 = 0, side = 0;
    double eye_height = 0, view_scale = 0;  // s_view = view_scale · |X − eye|
    struct Pool { P2 foot; double height; };
    std::vector<Pool> pools;
    double light_scale = 1;

    std::unordered_set<std::uint64_t> leaves;

    double cell_side(int level) const { return std::ldexp(side, -level); }

    // Separating-axis test of the cell against the convex polygon.
    bool overlaps(int level, std::uint64_t i, std::uint64_t j) const {
        const double a = cell_side(level), cx0 = x0 + double(i) * a, cy0 = y0 + double(j) * a;
        const P2 c[4] = {{cx0, cy0}, {cx0 + a, cy0}, {cx0 + a, cy0 + a}, {cx0, cy0 + a}};
        const std::size_t n = visible.size();
        for (std::size_t e = 0; e < n; ++e) {
            const P2& p = visible[e];
            const P2& q = visible[(e + 1) % n];
            bool all_out = true;
            for (const P2& k : c)
                if ((q.x - p.x) * (k.y - p.y) - (q.y - p.y) * (k.x - p.x) >= 0) { all_out = false; break; }
            if (all_out) return false;
        }
        // The square's own axes: the polygon's bounding box.
        return cx0 <= hx && cx0 + a >= lx && cy0 <= hy && cy0 + a >= ly;
    }

    bool needs_split(int level, std::uint64_t i, std::uint64_t j) const {
        if (level >= kMaxLevel) return false;
        const double a = cell_side(level), cx0 = x0 + double(i) * a, cy0 = y0 + double(j) * a;
        const double r_eye = rect_distance({0, 0}, cx0, cy0, cx0 + a, cy0 + a);
        double s = view_scale * std::hypot(eye_height, r_eye);
        for (const Pool& l : pools) {
            const double r = rect_distance(l.foot, cx0, cy0, cx0 + a, cy0 + a);
            s = std::min(s, light_scale * std::max(l.height, r / 2) / 4);
        }
        return a > s && overlaps(level, i, j);
    }

    bool is_leaf(int level, std::uint64_t i, std::uint64_t j) const {
        return leaves.count(cell_key(level, i, j)) != 0;
    }
    // Level of the leaf containing cell (level, i, j), or −1 when that cell is subdivided.
    int containing_leaf(int level, std::uint64_t i, std::uint64_t j) const {
        for (int m = level; m >= 0; --m)
            if (is_leaf(m, i >> (level - m), j >> (level - m))) return m;
        return -1;
    }

    // Builds the adaptive tree; false when it would exceed the leaf budget.
    bool build() {
        leaves.clear();
        struct Cell { int level; std::uint64_t i, j; };
        std::vector<Cell> stack{{0, 0, 0}};
        std::size_t visible_leaves = 0;
        while (!stack.empty()) {
            Cell c = stack.back();
            stack.pop_back();
            if (needs_split(c.level, c.i, c.j)) {
                for (int k = 0; k < 4; ++k) stack.push_back({c.level + 1, 2 * c.i + (k & 1), 2 * c.j + (k >> 1)});
                continue;
            }
            leaves.insert(cell_key(c.level, c.i, c.j));
            if (overlaps(c.level, c.i, c.j) && ++visible_leaves > kMaxLeaves) return false;
        }
        return balance();
    }

    // 2:1 balance across edges: a leaf whose edge neighbour lies in a leaf two or more levels
    // coarser splits that leaf (and is checked again, as are the new children).
    bool balance() {
        std::vector<std::uint64_t> work(leaves.begin(), leaves.end());
        while (!work.empty()) {
            const std::uint64_t key = work.back();
            work.pop_back();
            if (!leaves.count(key)) continue;
            const int level = int(key >> 56);
            const std::uint64_t i = (key >> 28) & 0xfffffff, j = key & 0xfffffff, n = 1ull << level;
            const long long di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
            for (int d = 0; d < 4; ++d) {
                const long long ni = (long long)i + di[d], nj = (long long)j + dj[d];
                if (ni < 0 || nj < 0 || ni >= (long long)n || nj >= (long long)n) continue;
                const int m = containing_leaf(level, std::uint64_t(ni), std::uint64_t(nj));
                if (m < 0 || m >= level - 1) continue;
                const std::uint64_t ci = std::uint64_t(ni) >> (level - m), cj = std::uint64_t(nj) >> (level - m);
                leaves.erase(cell_key(m, ci, cj));
                for (int k = 0; k < 4; ++k) {
                    const std::uint64_t child = cell_key(m + 1, 2 * ci + (k & 1), 2 * cj + (k >> 1));
                    leaves.insert(child);
                    work.push_back(child);
                }
                work.push_back(key);
                break;
            }
            if (leaves.size() > 8 * kMaxLeaves + 64) return false;
        }
        return true;
    }

    // True when the neighbour across a side is subdivided (its half-size cells meet there).
    bool finer(int level, std::uint64_t i, std::uint64_t j, long long di, long long dj) const {
        const long long ni = (long long)i + di, nj = (long long)j + dj, n = 1ll << level;
        if (ni < 0 || nj < 0 || ni >= n || nj >= n) return false;
        return containing_leaf(level, std::uint64_t(ni), std::uint64_t(nj)) < 0;
    }
};

}  // namespace

TriangleMesh tessellate_plane(const Plane& p, double max_error, const TessellationView& view) {
    TriangleMesh m;
    m.material = p.material;
    const Vec3 n = normalize(p.normal);
    const double far = view.far_distance;
    if (!(dot(n, n) > 0) || !(far > 0) || !std::isfinite(far)) return m;
    // In-plane axes as the ray tracer's plane parameters, e1 × e2 = n (so counter-clockwise in
    // (u, v) is counter-clockwise about n); 2-D origin at the eye's foot point.
    const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 e1 = normalize(cross(n, helper)), e2 = cross(n, e1);
    const double eye_height = dot(view.eye - p.point, n);
    if (!(std::abs(eye_height) < far)) return m;
    const Vec3 origin = view.eye - eye_height * n;

    Quadtree t;
    const double half = std::sqrt(far * far - eye_height * eye_height);
    t.visible = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
    const Mat4& c = view.world_to_clip;
    for (int row = 0; row < 3 && t.visible.size() >= 3; ++row) {
        for (double sign : {1.0, -1.0}) {
            const Vec3 g{c(3, 0) + sign * c(row, 0), c(3, 1) + sign * c(row, 1), c(3, 2) + sign * c(row, 2)};
            const double w = c(3, 3) + sign * c(row, 3);
            // g·(origin + x e1 + y e2) + w ≥ 0, scaled to unit gradient against overflow.
            const double scale = std::max(length(g), std::abs(w));
            if (!(scale > 0)) continue;
            t.visible = clip_half_plane(t.visible, dot(g, e1) / scale, dot(g, e2) / scale,
                                        (dot(g, origin) + w) / scale);
        }
    }
    if (t.visible.size() < 3) return m;
    double lx = INFINITY, ly = INFINITY, hx = -INFINITY, hy = -INFINITY, area2 = 0;
    for (std::size_t i = 0; i < t.visible.size(); ++i) {
        const P2& a = t.visible[i];
        const P2& b = t.visible[(i + 1) % t.visible.size()];
        lx = std::min(lx, a.x); ly = std::min(ly, a.y); hx = std::max(hx, a.x); hy = std::max(hy, a.y);
        area2 += a.x * b.y - b.x * a.y;
    }
    t.side = std::max(hx - lx, hy - ly);
    if (!(area2 > 1e-18 * t.side * t.side) || !std::isfinite(t.side)) return m;
    t.x0 = t.lx = lx;
    t.y0 = t.ly = ly;
    t.hx = hx;
    t.hy = hy;
    t.eye_height = eye_height;
    for (std::size_t i = 0; i < view.light_positions.size(); ++i) {
        const Vec3& l = view.light_positions[i];
        double h = std::abs(dot(l - origin, n));
        // A narrow spot's pool is smaller than its height: its radius h·spread sets the cells.
        if (i < view.light_spread.size() && view.light_spread[i] > 0 && view.light_spread[i] < 1)
            h *= view.light_spread[i];
        if (h > 0 && std::isfinite(h)) t.pools.push_back({{dot(l - origin, e1), dot(l - origin, e2)}, h});
    }

    // Budget: relax the view term up to cells as large as their distance, then the lights.
    const double eps_view = std::isfinite(max_error) ? std::max(max_error, 1e-9) : 1.0;
    double view_factor = 1;
    for (int attempt = 0;; ++attempt) {
        t.view_scale = eps_view * view_factor;
        if (t.build()) {
            std::size_t tris = 0;
            for (std::uint64_t key : t.leaves) {
                const int level = int(key >> 56);
                const std::uint64_t i = (key >> 28) & 0xfffffff, j = key & 0xfffffff;
                if (!t.overlaps(level, i, j)) continue;
                int mids = t.finer(level, i, j, 1, 0) + t.finer(level, i, j, -1, 0) +
                           t.finer(level, i, j, 0, 1) + t.finer(level, i, j, 0, -1);
                tris += mids ? 4 + mids : 2;
            }
            if (tris <= kMaxTriangles) break;
        }
        if (t.view_scale < 1) view_factor *= std::sqrt(2.0);  // ≈ halves the triangles
        else t.light_scale *= std::sqrt(2.0);
        if (attempt > 400) return m;  // unreachable: a relaxed field leaves the root alone
    }

    // Emit: integer vertex coordinates at level kMaxLevel + 1 (cell centres of the finest
    // level are representable), shared through a map.
    const double unit = std::ldexp(t.side, -(kMaxLevel + 1));
    const double u_off = dot(origin - p.point, e1), v_off = dot(origin - p.point, e2);
    std::unordered_map<std::uint64_t, std::uint32_t> index;
    auto vertex = [&](std::uint64_t ix, std::uint64_t iy) {
        const std::uint64_t key = (ix << 32) | iy;
        auto [it, fresh] = index.try_emplace(key, std::uint32_t(m.positions.size()));
        if (fresh) {
            const double x = t.x0 + double(ix) * unit, y = t.y0 + double(iy) * unit;
            m.positions.push_back(origin + x * e1 + y * e2);
            m.normals.push_back(n);
            m.uv.push_back({x + u_off, y + v_off});
        }
        return it->second;
    };
    std::vector<std::uint64_t> sorted(t.leaves.begin(), t.leaves.end());
    std::sort(sorted.begin(), sorted.end());  // deterministic vertex order
    for (std::uint64_t key : sorted) {
        const int level = int(key >> 56);
        const std::uint64_t i = (key >> 28) & 0xfffffff, j = key & 0xfffffff;
        if (!t.overlaps(level, i, j)) continue;
        const int sh = kMaxLevel + 1 - level;
        const std::uint64_t X0 = i << sh, Y0 = j << sh, A = 1ull << sh, H = A / 2;
        // Boundary walk counter-clockwise: bottom, right, top, left, with the midpoints of sides
        // whose neighbour is finer.
        const bool mid[4] = {t.finer(level, i, j, 0, -1), t.finer(level, i, j, 1, 0),
                             t.finer(level, i, j, 0, 1), t.finer(level, i, j, -1, 0)};
        const std::uint32_t c00 = vertex(X0, Y0), c10 = vertex(X0 + A, Y0);
        const std::uint32_t c11 = vertex(X0 + A, Y0 + A), c01 = vertex(X0, Y0 + A);
        if (!(mid[0] || mid[1] || mid[2] || mid[3])) {
            m.indices.insert(m.indices.end(), {c00, c10, c11, c00, c11, c01});
            continue;
        }
        std::vector<std::uint32_t> ring{c00};
        if (mid[0]) ring.push_back(vertex(X0 + H, Y0));
        ring.push_back(c10);
        if (mid[1]) ring.push_back(vertex(X0 + A, Y0 + H));
        ring.push_back(c11);
        if (mid[2]) ring.push_back(vertex(X0 + H, Y0 + A));
        ring.push_back(c01);
        if (mid[3]) ring.push_back(vertex(X0, Y0 + H));
        const std::uint32_t centre = vertex(X0 + H, Y0 + H);
        for (std::size_t k = 0; k < ring.size(); ++k)
            m.indices.insert(m.indices.end(), {centre, ring[k], ring[(k + 1) % ring.size()]});
    }
    return m;
}

}  // namespace imgtool::render
