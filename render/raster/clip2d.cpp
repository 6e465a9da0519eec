// The course's 2D clipping: window-edge coordinates, outcodes, Cohen–Sutherland with
// α-clipping, and Sutherland–Hodgman against a convex polygon by its edges' outer normals.
#include "render/raster/clip2d.hpp"

#include <algorithm>
#include <cmath>

namespace imgtool::render::raster::clip2d {
namespace {

bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

Vec2 lerp(Vec2 a, Vec2 b, double alpha) {
    return {a.x + alpha * (b.x - a.x), a.y + alpha * (b.y - a.y)};
}

// Places a point cut by rectangle edge `edge` (0 L, 1 R, 2 B, 3 T) exactly onto it.
void snap_to_edge(Vec2& p, int edge, const Window& w) {
    switch (edge) {
        case 0:
            p.x = w.xmin;
            break;
        case 1:
            p.x = w.xmax;
            break;
        case 2:
            p.y = w.ymin;
            break;
        case 3:
            p.y = w.ymax;
            break;
        default:
            break;
    }
}

// A result of clipping lies in the window; this only undoes rounding (a crossing point computed
// between two points on or inside an earlier edge can land an ulp beyond it).
Vec2 clamp_into(Vec2 p, const Window& w) {
    return {std::clamp(p.x, w.xmin, w.xmax), std::clamp(p.y, w.ymin, w.ymax)};
}

bool valid(const Window& w) {
    return std::isfinite(w.xmin) && std::isfinite(w.xmax) && std::isfinite(w.ymin) &&
           std::isfinite(w.ymax) && w.xmin <= w.xmax && w.ymin <= w.ymax;
}

// Drops consecutive equal vertices (cyclically); fewer than 3 left means nothing is left.
void remove_duplicates(std::vector<Vec2>& poly) {
    std::vector<Vec2> out;
    out.reserve(poly.size());
    for (const Vec2& p : poly)
        if (out.empty() || !(out.back() == p)) out.push_back(p);
    while (out.size() > 1 && out.back() == out.front()) out.pop_back();
    if (out.size() < 3) out.clear();
    poly = std::move(out);
}

// One Sutherland–Hodgman pass against the half-plane edge_wec(P) ≥ 0; `snap` places a crossing
// point exactly on the edge when the edge allows it (axis-parallel edges).
template <class Wec, class Snap>
std::vector<Vec2> clip_against(const std::vector<Vec2>& in, Wec edge_wec_of, Snap snap) {
    std::vector<Vec2> out;
    out.reserve(in.size() + 2);
    const std::size_t n = in.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 p = in[i], q = in[(i + 1) % n];
        const double dp = edge_wec_of(p), dq = edge_wec_of(q);
        if (dp >= 0) out.push_back(p);
        // From the inside end to the outside end: α = wec(In) / (wec(In) − wec(Out)).
        if ((dp > 0 && dq < 0) || (dp < 0 && dq > 0)) {
            const Vec2 in_end = dp > 0 ? p : q, out_end = dp > 0 ? q : p;
            const double d_in = dp > 0 ? dp : dq, d_out = dp > 0 ? dq : dp;
            Vec2 x = lerp(in_end, out_end, d_in / (d_in - d_out));
            snap(x);
            out.push_back(x);
        }
    }
    return out;
}

}  // namespace

std::array<double, 4> wec(Vec2 p, const Window& w) {
    return {p.x - w.xmin, w.xmax - p.x, p.y - w.ymin, w.ymax - p.y};
}

std::uint8_t outcode(Vec2 p, const Window& w) {
    const std::array<double, 4> e = wec(p, w);
    std::uint8_t code = 0;
    for (int i = 0; i < 4; ++i)
        if (!(e[std::size_t(i)] >= 0)) code |= std::uint8_t(1u << i);  // NaN counts as outside
    return code;
}

std::optional<ClippedSegment> clip_line(Vec2 p1, Vec2 p2, const Window& w) {
    if (!valid(w) || !finite(p1) || !finite(p2)) return std::nullopt;
    const std::uint8_t o1 = outcode(p1, w), o2 = outcode(p2, w);
    if ((o1 | o2) == 0) return ClippedSegment{p1, p2, 0, 1};  // trivial accept
    if ((o1 & o2) != 0) return std::nullopt;                  // trivial reject

    const std::array<double, 4> e1 = wec(p1, w), e2 = wec(p2, w);
    double alpha_in = 0, alpha_out = 1;
    int edge_in = -1, edge_out = -1;
    for (int i = 0; i < 4; ++i) {
        const std::uint8_t bit = std::uint8_t(1u << i);
        if (!((o1 | o2) & bit)) continue;
        const std::size_t k = std::size_t(i);
        const double alpha = e1[k] / (e1[k] - e2[k]);  // the two signs differ: no zero division
        if (o1 & bit) {
            if (alpha > alpha_in) {
                alpha_in = alpha;
                edge_in = i;
            }
        } else if (alpha < alpha_out) {
            alpha_out = alpha;
            edge_out = i;
        }
    }
    if (alpha_in > alpha_out) return std::nullopt;  // leaves one edge before entering the other

    ClippedSegment s{p1, p2, alpha_in, alpha_out};
    if (edge_in >= 0) {
        s.p1 = lerp(p1, p2, alpha_in);
        snap_to_edge(s.p1, edge_in, w);
    }
    if (edge_out >= 0) {
        s.p2 = lerp(p1, p2, alpha_out);
        snap_to_edge(s.p2, edge_out, w);
    }
    s.p1 = clamp_into(s.p1, w);
    s.p2 = clamp_into(s.p2, w);
    return s;
}

double edge_wec(Vec2 p, Vec2 q_i, Vec2 q_next) {
    const double dx = q_next.x - q_i.x, dy = q_next.y - q_i.y;
    const double nx = dy, ny = -dx;  // outer normal of a counter-clockwise edge
    return -(nx * (p.x - q_i.x) + ny * (p.y - q_i.y));
}

bool is_convex_ccw(const std::vector<Vec2>& poly) {
    const std::size_t n = poly.size();
    if (n < 3) return false;
    double twice_area = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 a = poly[i], b = poly[(i + 1) % n], c = poly[(i + 2) % n];
        if (!finite(a)) return false;
        // z of (b − a) × (c − b): ≥ 0 is a left turn (or straight on)
        const double turn = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
        if (turn < 0) return false;
        twice_area += a.x * b.y - b.x * a.y;  // shoelace formula
    }
    // Left turns and a positive area still admit a pentagram (winding twice); every vertex on
    // the inner side of every edge (each edge a supporting line) rules it out.
    if (!(twice_area > 0)) return false;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j)
            if (edge_wec(poly[j], poly[i], poly[(i + 1) % n]) < 0) return false;
    return true;
}

std::vector<Vec2> clip_polygon(const std::vector<Vec2>& subject, const std::vector<Vec2>& window) {
    if (subject.size() < 3 || !is_convex_ccw(window)) return {};
    for (const Vec2& p : subject)
        if (!finite(p)) return {};
    std::vector<Vec2> poly = subject;
    const std::size_t m = window.size();
    for (std::size_t i = 0; i < m && !poly.empty(); ++i) {
        const Vec2 q = window[i], q_next = window[(i + 1) % m];
        if (q == q_next) continue;  // a repeated window vertex has no edge
        poly = clip_against(
            poly, [&](Vec2 p) { return edge_wec(p, q, q_next); }, [](Vec2&) {});
    }
    remove_duplicates(poly);
    return poly;
}

std::vector<Vec2> clip_polygon(const std::vector<Vec2>& subject, const Window& w) {
    if (subject.size() < 3 || !valid(w)) return {};
    for (const Vec2& p : subject)
        if (!finite(p)) return {};
    std::vector<Vec2> poly = subject;
    for (int edge = 0; edge < 4 && !poly.empty(); ++edge)
        poly = clip_against(
            poly, [&](Vec2 p) { return wec(p, w)[std::size_t(edge)]; },
            [&](Vec2& p) { snap_to_edge(p, edge, w); });
    for (Vec2& p : poly) p = clamp_into(p, w);
    remove_duplicates(poly);
    return poly;
}

}  // namespace imgtool::render::raster::clip2d
