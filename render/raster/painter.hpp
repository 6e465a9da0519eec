// The painter's algorithm for vector output: window-space triangles (feedback mode,
// render/raster/feedback.hpp) ordered far to near so that drawing them in that order, each
// covering what came before, shows what the depth buffer would have shown.
//
// Newell, Newell & Sancha, "A solution to the hidden surface problem" (ACM 1972), as the course
// (and Foley–van Dam §15.5) present it: sort by depth, then check the pairs the sort may get
// wrong — those whose depth ranges overlap — with Newell's tests, cheapest first:
//   1, 2. the x extents, the y extents do not overlap;
//   3.    P is entirely behind Q's plane (on the far side, z growing away from the eye);
//   4.    Q is entirely in front of P's plane;
//   5.    the projections do not overlap.
// Here every pair whose projections overlap gets a "draw P before Q" constraint (test 5 first,
// so that only real occlusions constrain the order), decided by the z extents, then tests 3 and
// 4 in both directions, then exactly: window z is affine over a triangle, so the sign of
// z_P − z_Q at the vertices of the overlap polygon (P's projection clipped by Q's) decides.
// A mixed sign means the triangles interpenetrate: P is split by Q's plane. The order is then a
// topological sort of the constraints (Kahn), preferring the farthest key (max z) among the
// triangles that are ready: the plain depth sort wherever it is right. Overlapping coplanar
// triangles keep the first submitted on top, as GL's LESS depth test does.
//
// Known failure case of the plain sort, handled: a cyclic overlap (A over B over C over A, no
// two of them intersecting). The topological sort stalls; the cycle is found by walking back
// along the constraints, and one of its triangles is split by the plane of another member that
// cuts it strictly; the pieces are ordered again. When no member's plane cuts another (or the
// budget is spent: `max_splits` in all, 1024 cycle splits, each followed by a new sort), the
// farthest triangle of the cycle is drawn first anyway and the constraints it breaks are
// counted in `unresolved_pairs` (an interpenetrating pair past the budget likewise keeps the
// sort's order and is counted). Shipped scenes need a few hundred splits at most (polygons.json:
// 79 of 19 000 triangles); a soup of 40 large random triangles needs about a thousand.
//
// Tolerances: `depth_epsilon` (window z) below which two surfaces count as touching, and
// `area_epsilon_px2` below which an overlap (or a triangle) counts as empty — shared edges of a
// mesh touch, they do not overlap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>  // feedback.hpp uses std::uint8_t without including it
#include <span>
#include <vector>

#include "render/raster/feedback.hpp"
#include "render/raster/vecf.hpp"

namespace imgtool::render::raster {

struct WindowPoint {
    double x = 0, y = 0, z = 0;  // window pixels (y up) and window depth in [0, 1]
};

struct PaintTriangle {
    std::array<WindowPoint, 3> window{};
    Vec3f linear_rgb;         // flat fill: the mean of the source triangle's vertex colours
    std::size_t source = 0;   // index of the feedback primitive it is (a piece of)
};

struct PainterOptions {
    double depth_epsilon = 1e-6;
    double area_epsilon_px2 = 1e-4;
    long max_splits = -1;  // -1: 4 · triangles + 4096; 0: never split (shows the failure cases)
};

struct PainterStats {
    std::size_t triangles_in = 0;
    std::size_t degenerate = 0;           // dropped: no projected area, or not finite
    std::size_t overlapping_pairs = 0;    // pairs whose projections overlap
    std::size_t depth_sort_wrong = 0;     // of those, pairs the plain sort by max z misorders
    std::size_t split_intersecting = 0;   // triangles split by an interpenetrating one's plane
    std::size_t split_cyclic = 0;         // triangles split to break a cyclic overlap
    std::size_t cycles = 0;               // cyclic overlaps found
    std::size_t unresolved_pairs = 0;     // constraints broken (cycles that could not be split)
};

struct PainterResult {
    std::vector<PaintTriangle> triangles;  // far to near
    PainterStats stats;
};

// The triangles of `primitives` (points and lines are ignored) in painter's order.
PainterResult painter_order(std::span<const FeedbackPrimitive> primitives, const PainterOptions& options = {});

}  // namespace imgtool::render::raster
