// Clipping in homogeneous clip space before the perspective divide, against the six planes of the
// course's window-edge coordinates WEC(P) = (w+x, w−x, w+y, w−y, w+z, w−z) (a point is inside
// when all six are ≥ 0): outcodes with trivial accept and reject, α-clipping of lines
// α = wec(P1) / (wec(P1) − wec(P2)), and Sutherland–Hodgman for polygons. Attributes are
// interpolated linearly in clip space at the clip points (correct: clip space is before the
// divide, so linear there is perspective-correct after it).
#pragma once

#include <array>
#include <cstdint>

namespace imgtool::render::raster {

// Most floats a vertex carries beside its position (colours, texture coordinates, eye-space
// position and normal for per-pixel lighting, world position for procedural textures).
inline constexpr int kMaxVaryings = 24;

struct ClipVertex {
    float x = 0, y = 0, z = 0, w = 1;          // clip coordinates
    std::array<float, kMaxVaryings> v{};        // varyings; only the first `count` are used
};

// Outcode bits, one per WEC plane, set when wec_i(P) < 0 (outside that plane).
enum ClipPlaneBit : std::uint8_t {
    clip_left = 1, clip_right = 2, clip_bottom = 4, clip_top = 8, clip_near = 16, clip_far = 32
};
inline constexpr int kClipPlanes = 6;

// wec_i(P) for i = 0..5 in the order left, right, bottom, top, near, far.
float wec(const ClipVertex& p, int plane);
std::uint8_t outcode(float x, float y, float z, float w);
inline std::uint8_t outcode(const ClipVertex& p) { return outcode(p.x, p.y, p.z, p.w); }

// A convex polygon after clipping: a triangle clipped by 6 planes has at most 3 + 6 vertices.
inline constexpr int kMaxClippedVertices = 3 + kClipPlanes + 1;
struct ClippedPolygon {
    int size = 0;
    std::array<ClipVertex, kMaxClippedVertices> v;
};

// Sutherland–Hodgman: clips the convex polygon `in` (size ≤ 4) against the planes whose bits are
// set in `planes` (the union of the vertices' outcodes; 0 returns `in` unchanged). `varyings`
// is how many of ClipVertex::v to interpolate. The result has size 0 (fully outside) or ≥ 3.
void clip_polygon(const ClipVertex* in, int n, std::uint8_t planes, int varyings, ClippedPolygon& out);

// Lines: trivial accept (outcode(P1) | outcode(P2) == 0) and reject (outcode(P1) & outcode(P2)
// != 0), otherwise α-clipping against each plane the segment crosses. Returns false when nothing
// is left; a and b are replaced by the clipped end points.
bool clip_line(ClipVertex& a, ClipVertex& b, int varyings);

}  // namespace imgtool::render::raster
