// Ranged packet traversal of the BVH (the algorithm is described in render/ray/packet.hpp).
#pragma once

#include "render/ray/bvh.hpp"
#include "render/ray/packet.hpp"

namespace imgtool::render {

namespace detail {

// Rays lo..hi of a group of four as a bit mask.
inline unsigned lanes(int lo, int hi) { return (0xfu << lo) & (0xfu >> (3 - hi)); }

// Shrinks [first, last] to the rays that enter node n: early hit on the group of `first`,
// then the interval cull, then a scan, four rays at a time, from both ends. False when no
// ray of the range enters.
inline bool packet_enters(const float lo[3], const float hi[3], const RayPacket& pk, int& first, int& last) {
    const int g_last = last >> 2;
    int g = first >> 2;
    unsigned m = pk.enter4(lo, hi, g) & lanes(first & 3, g == g_last ? last & 3 : 3);
    if (!m) {
        if (!pk.may_enter(lo, hi)) return false;
        do {
            if (++g > g_last) return false;
            m = pk.enter4(lo, hi, g) & lanes(0, g == g_last ? last & 3 : 3);
        } while (!m);
    }
    first = 4 * g + __builtin_ctz(m);
    // The last ray that enters: at the latest, `first` itself.
    for (int h = g_last;; --h) {
        unsigned mh = h == g ? m : pk.enter4(lo, hi, h) & lanes(0, h == g_last ? last & 3 : 3);
        if (mh) {
            last = 4 * h + 31 - __builtin_clz(mh);
            return true;
        }
    }
}

// Tests the primitives [offset, offset + count) of a leaf with box (lo, hi) for every ray of
// [first, last] that enters the box.
template <class Test>
void packet_leaf(const float lo[3], const float hi[3], std::uint32_t offset, std::uint32_t count,
                 RayPacket& pk, int first, int last, Test& test) {
    bool any = false;
    for (int g = first >> 2; g <= last >> 2; ++g) {
        unsigned m = pk.enter4(lo, hi, g) & lanes(g == first >> 2 ? first & 3 : 0, g == last >> 2 ? last & 3 : 3);
        while (m) {
            const int i = 4 * g + __builtin_ctz(m);
            m &= m - 1;
            bool hit = false;
            for (std::uint32_t j = 0; j < count; ++j) hit |= test(i, offset + j);
            if (hit) {
                pk.update_bound(i);
                any = true;
            }
        }
    }
    if (any) pk.update_max_best();
}

}  // namespace detail

template <class Test, class Single>
void Bvh::traverse_packet(RayPacket& pk, Stats& stats, Test&& test, Single&& single) const {
    if (nodes_.empty() || pk.n == 0) return;
    struct Entry {
        std::uint32_t node;
        int first, last;
    };
    Entry stack[128];
    int sp = 0;
    Entry cur{0, 0, pk.n - 1};
    for (;;) {
        const BvhNode& n = nodes_[cur.node];
        ++stats.node_visits;
        if (detail::packet_enters(n.lo, n.hi, pk, cur.first, cur.last)) {
            if (n.count > 0) {
                detail::packet_leaf(n.lo, n.hi, n.offset, n.count, pk, cur.first, cur.last, test);
            } else if (cur.last - cur.first < kPacketSingleRays) {
                // The bundle has diverged: the few rays left continue one by one.
                for (int i = cur.first; i <= cur.last; ++i) single(i, cur.node);
                pk.update_max_best();
            } else {
                // Near child first, by the packet's common direction sign on the split axis.
                std::uint32_t first = n.offset, second = n.offset + 1;
                if (pk.neg[n.axis]) std::swap(first, second);
                stack[sp++] = {second, cur.first, cur.last};
                cur.node = first;
                continue;
            }
        }
        if (sp == 0) return;
        cur = stack[--sp];
    }
}

}  // namespace imgtool::render
