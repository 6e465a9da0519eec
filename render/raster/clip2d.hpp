// The course's 2D clipping algorithms on their own, for teaching and tests (the pipeline clips
// in homogeneous space, render/raster/clip.hpp): window-edge coordinates of a point against a
// rectangular window, 4-bit outcodes, Cohen–Sutherland line clipping with trivial accept/reject
// and α-clipping, and Sutherland–Hodgman clipping of a polygon against a convex polygon by the
// outer normals of its edges. The window is closed: a point with wec = 0 is inside.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace imgtool::render::raster::clip2d {

struct Vec2 {
    double x = 0, y = 0;
};
constexpr bool operator==(const Vec2& a, const Vec2& b) { return a.x == b.x && a.y == b.y; }

// The clip window [xmin, xmax] × [ymin, ymax]; the default is the course's [−1, 1]².
struct Window {
    double xmin = -1, xmax = 1, ymin = -1, ymax = 1;
};

// Window-edge coordinates in the order left, right, bottom, top. The course's form for the
// window [−1, 1]² is WEC(P) = (1 + x, 1 − x, 1 + y, 1 − y); for any rectangle
//   wec_L = x − xmin,  wec_R = xmax − x,  wec_B = y − ymin,  wec_T = ymax − y,
// each the distance to that edge, positive on the inner side.
std::array<double, 4> wec(Vec2 p, const Window& w);

// Outcode bits, one per edge: bit i is set when wec_i(P) < 0 (P is beyond edge i).
enum OutcodeBit : std::uint8_t { left = 1, right = 2, bottom = 4, top = 8 };
std::uint8_t outcode(Vec2 p, const Window& w);

// A clipped segment: P(α) = P1 + α·(P2 − P1) for α in [alpha_in, alpha_out] ⊆ [0, 1], the part
// of the original segment P1P2 inside the window; p1 = P(alpha_in), p2 = P(alpha_out).
struct ClippedSegment {
    Vec2 p1, p2;
    double alpha_in = 0, alpha_out = 1;
};

// Cohen–Sutherland with α-clipping:
//   outcode(P1) | outcode(P2) = 0  → trivial accept (the segment unchanged, α = 0 and 1);
//   outcode(P1) & outcode(P2) ≠ 0  → trivial reject (both beyond the same edge);
//   otherwise, for every edge i whose bit is set in either outcode,
//     α_i = wec_i(P1) / (wec_i(P1) − wec_i(P2)),
//   entering (P1 outside i) gives α_in = max(α_in, α_i), leaving (P2 outside i) gives
//   α_out = min(α_out, α_i); α_in > α_out rejects what the outcodes could not (a diagonal
//   segment passing a corner outside). A segment touching the window in one point (α_in =
//   α_out) is kept as that point. Clipped ends are placed exactly on the edge that cut them.
// An empty window (xmin > xmax or ymin > ymax) or a non-finite input gives nothing.
std::optional<ClippedSegment> clip_line(Vec2 p1, Vec2 p2, const Window& w);

// Window-edge coordinate of P against the directed edge Q_i → Q_(i+1) of a counter-clockwise
// convex polygon: with the outer normal n = (dy, −dx) of the edge direction d = Q_(i+1) − Q_i,
//   wec_i(P) = −(n · (P − Q_i)),
// positive inside (n is not normalised: wec is the distance times |Q_(i+1) − Q_i|, which α does
// not notice). For the rectangle's edges it is the rectangle's wec times the edge length.
double edge_wec(Vec2 p, Vec2 q_i, Vec2 q_next);

// True when `poly` has at least 3 vertices and turns left at every vertex (strictly convex up to
// collinear vertices, counter-clockwise, positive area).
bool is_convex_ccw(const std::vector<Vec2>& poly);

// Sutherland–Hodgman against each edge of the convex counter-clockwise `window` in turn: walk
// the subject's edges P → Q, keep P when wec_i(P) ≥ 0, and add the crossing point
//   P + α·(Q − P), α = wec_i(P) / (wec_i(P) − wec_i(Q)),
// when P and Q are strictly on opposite sides (computed from the inside end towards the outside
// end, so an edge shared by two subjects clips to the same point). A vertex on the edge is kept
// once, never duplicated. The subject may be any simple polygon (a concave one can come out with
// zero-width bridges along the window's edges, as Sutherland–Hodgman does). The result has 0
// vertices (outside, degenerate, or a window that is not convex counter-clockwise) or ≥ 3.
std::vector<Vec2> clip_polygon(const std::vector<Vec2>& subject, const std::vector<Vec2>& window);

// The same against the rectangle, with wec_L..wec_T above as the four edge functions.
std::vector<Vec2> clip_polygon(const std::vector<Vec2>& subject, const Window& w);

}  // namespace imgtool::render::raster::clip2d
