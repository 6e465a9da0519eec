// Ranged packet traversal of the BVH (the algorithm is described in render/packet.hpp).
#pragma once

#include "render/bvh.hpp"
#include "render/packet.hpp"

namespace imgtool::render {

namespace detail {

// Shrinks [first, last] to the rays that enter node n: early hit on `first`, then the
// interval cull, then a scan from both ends. False when no ray of the range enters.
inline bool packet_enters(const BvhNode& n, const RayPacket& pk, int& first, int& last) {
    float t;
    if (!Bvh::slab(n, pk.pre[first], pk.best[first], t)) {
        if (!pk.may_enter(n.lo, n.hi)) return false;
        do {
            if (++first > last) return false;
        } while (!Bvh::slab(n, pk.pre[first], pk.best[first], t));
    }
    while (last > first && !Bvh::slab(n, pk.pre[last], pk.best[last], t)) --last;
    return true;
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
        if (detail::packet_enters(n, pk, cur.first, cur.last)) {
            if (n.count > 0) {
                bool any = false;
                for (int i = cur.first; i <= cur.last; ++i) {
                    float t;
                    if (!slab(n, pk.pre[i], pk.best[i], t)) continue;
                    for (std::uint32_t j = 0; j < n.count; ++j)
                        any |= test(i, n.offset + j);
                }
                if (any) pk.update_max_best();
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
