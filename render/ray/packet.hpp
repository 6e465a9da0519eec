// Beam tracing in its modern form: a coherent bundle (packet) of up to 64 rays with a common
// origin — the primary rays of an 8×8 pixel block of a pinhole camera — traced together
// through the BVH, so the upper levels of the tree are fetched and tested once per packet
// instead of once per ray.
//
// Per node the packet keeps a range [first, last] of rays that may still hit (Overbeck,
// Ramamoorthi, Mark 2008, "Large ray packets for real-time Whitted ray tracing"):
//   1. early hit: if ray `first` enters the box, the node is entered at once;
//   2. interval culling (Boulos et al. 2006; the beam/frustum test of Wald et al. 2007):
//      with all directions of one sign per axis, 1/d_k lies in [lo_k, hi_k] for every ray, so
//      interval arithmetic gives a lower bound of every ray's entry distance and an upper bound
//      of every ray's exit distance; when the bound says "entry after exit" no ray of the
//      packet hits and the node is culled with one test;
//   3. otherwise the range is shrunk from both ends to the first and last rays that hit.
// Where the bundle diverges — the range holds only a few rays — the packet falls back to
// single rays: each remaining ray continues alone through the subtree (Bvh::traverse from
// that node). Packets whose rays do not share an origin or whose direction signs differ
// (the bundle straddles an axis) are traced as single rays from the start.
#pragma once

#include <cstdint>

#include "render/scene/ray.hpp"

namespace imgtool::render {

inline constexpr int kPacketMax = 64;
// Ranges of at most this many rays leave the packet and continue as single rays.
inline constexpr int kPacketSingleRays = 4;

// Position (x, y) in an 8×8 block of the i-th ray in Morton (Z) order: x from the even bits of
// i, y from the odd ones. Packets are filled in this order so that any contiguous range of
// rays [first, last] covers a compact square-ish region rather than whole rows.
inline void packet_position(int i, int& x, int& y) {
    x = (i & 1) | (i >> 1 & 2) | (i >> 2 & 4);
    y = (i >> 1 & 1) | (i >> 2 & 2) | (i >> 3 & 4);
}

// Calls f(i, x, y) for the pixels (x, y) of the 8×8 block with top-left (bx, by) that lie in a
// w×h grid, in packet order, i counting from 0; returns how many there were.
template <class F>
int for_each_in_block(int bx, int by, int w, int h, F&& f) {
    int n = 0;
    for (int i = 0; i < kPacketMax; ++i) {
        int x, y;
        packet_position(i, x, y);
        if (bx + x < w && by + y < h) f(n++, bx + x, by + y);
    }
    return n;
}

struct RayPacket {
    int n = 0;
    alignas(32) RayPre pre[kPacketMax];
    double best[kPacketMax];
    // The float inverse directions and the float exit bound of each ray (Bvh::slab's values),
    // by axis, so that four rays are slab-tested at once with SSE; lanes past n are padding
    // that never enters a box (bound −∞).
    alignas(16) float idf_soa[3][kPacketMax];
    alignas(16) float bound[kPacketMax];
    // Common origin (float) and the interval of the float inverse direction per axis.
    float of[3], idf_lo[3], idf_hi[3];
    int neg[3];
    float max_best = 0;  // upper bound of best[] (float), for interval culling

    // Precomputes the rays; false when they are not coherent enough to be traced together
    // (different origins, a direction component of differing sign or zero, tmin differing).
    bool prepare(const Ray* r, int count);
    // After best[i] dropped: the float exit bound of ray i.
    void update_bound(int i) { bound[i] = best[i] > 3e38 ? INFINITY : float(best[i]) * (1 + 0x1p-20f); }
    // All bounds and max_best from best[].
    void update_max_best();
    // Bit j set when ray 4g + j enters the box (lo, hi) before its best: Bvh::slab for four rays.
    unsigned enter4(const float lo[3], const float hi[3], int g) const;

    // Interval test: false only when no ray of the packet can enter the box before its best.
    bool may_enter(const float lo[3], const float hi[3]) const;
};

}  // namespace imgtool::render
