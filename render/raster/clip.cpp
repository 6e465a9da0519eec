// Homogeneous clipping against the six planes WEC(P) = (w+x, w−x, w+y, w−y, w+z, w−z) ≥ 0:
// outcodes, Sutherland–Hodgman for polygons and α-clipping for lines (OpenGL 2.1 §2.12).
//
// Robustness rules, each kept by construction:
// - The sign of every wec is exact: the sum of two floats, evaluated in double, is either exact
//   or rounded without crossing zero, so "inside" (wec ≥ 0) is decided without error.
// - A vertex on a plane (wec = 0) is inside, and an intersection is made only for an edge whose
//   ends are strictly on opposite sides: a vertex on the plane never spawns a copy of itself.
// - An intersection is always computed from the inside end towards the outside end, with
//   α = wec(In) / (wec(In) − wec(Out)) ∈ (0, 1]; the result depends on the edge only, not on the
//   direction the polygon walks it, so two triangles sharing an edge clip it to the same bits.
// - The new point is placed exactly on its plane (x = −w for the left plane, …) and clamped
//   into every plane both edge ends satisfy (convexity says it lies there; only rounding could
//   move it out), so the output is inside every processed plane exactly and w ≥ 0 there.
// - A clipped vertex at the apex w = 0 of the volume is dropped (see clip_polygon).
// - Non-finite input positions give an empty result; the vertex count never exceeds
//   kMaxClippedVertices (a pass that would overflow, possible only for non-convex input,
//   gives an empty result); consecutive duplicates are dropped, fewer than 3 vertices → 0.
#include "render/raster/clip.hpp"

#include <algorithm>
#include <cmath>

namespace imgtool::render::raster {
namespace {

constexpr std::uint8_t kAllPlanes = 0x3F;

// wec_i evaluated in double: exact for most inputs and never of the wrong sign.
double wec_exact(const ClipVertex& p, int plane) {
    const double w = p.w;
    switch (plane) {
        case 0:
            return w + double(p.x);
        case 1:
            return w - double(p.x);
        case 2:
            return w + double(p.y);
        case 3:
            return w - double(p.y);
        case 4:
            return w + double(p.z);
        default:
            return w - double(p.z);
    }
}

bool finite_position(const ClipVertex& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w);
}

bool same_position(const ClipVertex& a, const ClipVertex& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w;
}

// Forces p inside the planes in `keep` (clamping x into [−w, w] and so on) and, when on_plane ≥
// 0, exactly onto that plane. Both are only ever asked where exact arithmetic already has the
// point, so each move is a rounding error. A point inside both planes of an axis has w ≥ |x| ≥ 0.
void constrain(ClipVertex& p, std::uint8_t keep, int on_plane) {
    if (on_plane >= 0) keep |= std::uint8_t(1u << on_plane);
    for (int axis = 0; axis < 3; ++axis)
        if (((keep >> (2 * axis)) & 3u) == 3u && p.w < 0) p.w = 0;
    float* coord[3] = {&p.x, &p.y, &p.z};
    for (int axis = 0; axis < 3; ++axis) {
        float& c = *coord[axis];
        const int lo = 2 * axis, hi = 2 * axis + 1;
        if (keep & (1u << lo)) c = std::max(c, -p.w);  // w + c ≥ 0
        if (keep & (1u << hi)) c = std::min(c, p.w);   // w − c ≥ 0
        if (on_plane == lo) c = -p.w;
        if (on_plane == hi) c = p.w;
    }
}

// P(α) = from + α·(to − from) for the position and the first `varyings` attributes.
ClipVertex interpolate(const ClipVertex& from, const ClipVertex& to, double alpha, int varyings) {
    auto mix = [alpha](float a, float b) {
        return float(double(a) + alpha * (double(b) - double(a)));
    };
    ClipVertex r;
    r.x = mix(from.x, to.x);
    r.y = mix(from.y, to.y);
    r.z = mix(from.z, to.z);
    r.w = mix(from.w, to.w);
    for (int i = 0; i < varyings; ++i)
        r.v[std::size_t(i)] = mix(from.v[std::size_t(i)], to.v[std::size_t(i)]);
    return r;
}

// The point where the edge In→Out crosses `plane`: α = wec(In) / (wec(In) − wec(Out)), with
// wec(In) > 0 > wec(Out), so the denominator is positive and α ∈ (0, 1].
ClipVertex intersect(const ClipVertex& in, double d_in, const ClipVertex& out, double d_out,
                     int plane, int varyings) {
    const double alpha = d_in / (d_in - d_out);
    ClipVertex r = interpolate(in, out, alpha, varyings);
    const std::uint8_t both_inside = std::uint8_t(~(outcode(in) | outcode(out)) & kAllPlanes);
    constrain(r, both_inside, plane);
    return r;
}

int clamp_varyings(int varyings) { return std::clamp(varyings, 0, kMaxVaryings); }

// Room for one pass over kMaxClippedVertices vertices: each edge emits at most two.
constexpr int kWorkCapacity = 2 * kMaxClippedVertices;
struct WorkPolygon {
    int size = 0;
    std::array<ClipVertex, kWorkCapacity> v;
};

// One Sutherland–Hodgman pass: walks the edges P→Q, keeps P when wec(P) ≥ 0 and adds the
// crossing point when P and Q are strictly on opposite sides.
void clip_against(const WorkPolygon& in, int plane, int varyings, WorkPolygon& out) {
    out.size = 0;
    for (int i = 0; i < in.size; ++i) {
        const ClipVertex& p = in.v[std::size_t(i)];
        const ClipVertex& q = in.v[std::size_t((i + 1) % in.size)];
        const double dp = wec_exact(p, plane), dq = wec_exact(q, plane);
        if (dp >= 0) out.v[std::size_t(out.size++)] = p;
        if (dp > 0 && dq < 0)
            out.v[std::size_t(out.size++)] = intersect(p, dp, q, dq, plane, varyings);
        else if (dp < 0 && dq > 0)
            out.v[std::size_t(out.size++)] = intersect(q, dq, p, dp, plane, varyings);
    }
}

}  // namespace

float wec(const ClipVertex& p, int plane) {
    switch (plane) {
        case 0:
            return p.w + p.x;
        case 1:
            return p.w - p.x;
        case 2:
            return p.w + p.y;
        case 3:
            return p.w - p.y;
        case 4:
            return p.w + p.z;
        case 5:
            return p.w - p.z;
        default:
            return 0;
    }
}

// Bit i is set when wec_i < 0; a NaN coordinate counts as outside every plane it touches
// (!(wec ≥ 0)), so it can never be trivially accepted.
std::uint8_t outcode(float x, float y, float z, float w) {
    std::uint8_t code = 0;
    if (!(w + x >= 0)) code |= clip_left;
    if (!(w - x >= 0)) code |= clip_right;
    if (!(w + y >= 0)) code |= clip_bottom;
    if (!(w - y >= 0)) code |= clip_top;
    if (!(w + z >= 0)) code |= clip_near;
    if (!(w - z >= 0)) code |= clip_far;
    return code;
}

void clip_polygon(const ClipVertex* in, int n, std::uint8_t planes, int varyings,
                  ClippedPolygon& out) {
    out.size = 0;
    if (n < 3 || n > kMaxClippedVertices) return;
    planes &= kAllPlanes;
    if (planes == 0) {
        std::copy(in, in + n, out.v.begin());
        out.size = n;
        return;
    }
    for (int i = 0; i < n; ++i)
        if (!finite_position(in[i])) return;
    varyings = clamp_varyings(varyings);

    WorkPolygon a, b;
    std::copy(in, in + n, a.v.begin());
    a.size = n;
    WorkPolygon* cur = &a;
    WorkPolygon* next = &b;
    for (int plane = 0; plane < kClipPlanes; ++plane) {
        if (!(planes & (1u << plane))) continue;
        clip_against(*cur, plane, varyings, *next);
        if (next->size < 3 || next->size > kMaxClippedVertices) return;
        std::swap(cur, next);
    }

    // Drop consecutive duplicates (a clip point rounding onto its neighbour), cyclically, and
    // vertices at the apex w = 0 of the clip volume (inside all six planes means x = y = z = 0
    // there). The apex has no NDC position, and it adds none to the polygon either: the points
    // λ·V, λ → 0, of an edge from V to the apex all divide to V's NDC position. A projection with
    // n > 0 never reaches it (there w + z and w − z cannot both be 0 at w = 0).
    for (int i = 0; i < cur->size; ++i) {
        const ClipVertex& p = cur->v[std::size_t(i)];
        if (p.w == 0) continue;
        if (out.size > 0 && same_position(p, out.v[std::size_t(out.size - 1)])) continue;
        out.v[std::size_t(out.size++)] = p;
    }
    while (out.size > 1 && same_position(out.v[std::size_t(out.size - 1)], out.v[0])) --out.size;
    if (out.size < 3) out.size = 0;
}

// Course's α-clipping, made symmetric in the two ends: end a moves to a + α_a·(b − a) with
// α_a = max over the planes a is outside of wec_i(a) / (wec_i(a) − wec_i(b)) (the last plane
// the segment enters through), b likewise from its side. The segment is empty when
// α_a + α_b ≥ 1 (it leaves a plane before entering another, or only touches a corner), the
// case outcodes alone cannot reject. Swapping a and b swaps the results exactly.
bool clip_line(ClipVertex& a, ClipVertex& b, int varyings) {
    if (!finite_position(a) || !finite_position(b)) return false;
    const std::uint8_t oa = outcode(a), ob = outcode(b);
    if ((oa | ob) == 0) return true;   // trivial accept
    if ((oa & ob) != 0) return false;  // trivial reject: both outside one plane
    varyings = clamp_varyings(varyings);

    double alpha_a = 0, alpha_b = 0;
    int plane_a = -1, plane_b = -1;
    for (int plane = 0; plane < kClipPlanes; ++plane) {
        const std::uint8_t bit = std::uint8_t(1u << plane);
        if (!((oa | ob) & bit)) continue;
        const double da = wec_exact(a, plane), db = wec_exact(b, plane);
        if (oa & bit) {  // da < 0 ≤ db
            const double alpha = da / (da - db);
            if (alpha > alpha_a) {
                alpha_a = alpha;
                plane_a = plane;
            }
        } else {  // db < 0 ≤ da
            const double alpha = db / (db - da);
            if (alpha > alpha_b) {
                alpha_b = alpha;
                plane_b = plane;
            }
        }
    }
    if (alpha_a + alpha_b >= 1) return false;

    // A non-empty clipped segment lies inside all six planes, so both new ends are clamped
    // into all of them (rounding only) and snapped onto the plane that cut them.
    ClipVertex na = a, nb = b;
    if (plane_a >= 0) {
        na = interpolate(a, b, alpha_a, varyings);
        constrain(na, kAllPlanes, plane_a);
    }
    if (plane_b >= 0) {
        nb = interpolate(b, a, alpha_b, varyings);
        constrain(nb, kAllPlanes, plane_b);
    }
    // A single point, or an end at the apex w = 0 (the whole segment then divides to one point).
    if (same_position(na, nb) || na.w == 0 || nb.w == 0) return false;
    a = na;
    b = nb;
    return true;
}

}  // namespace imgtool::render::raster
