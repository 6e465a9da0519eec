// Ranged packet traversal of the 4-wide BVH (the algorithm of render/ray/packet.hpp on Bvh4
// nodes): the packet's range [first, last] is shrunk per child box (early hit, interval cull,
// scan from both ends, detail::packet_enters); inner children are entered nearest first by the
// entry distance of their range's first ray; a leaf is tested for each ray of the range that
// enters its box; a range of at most kPacketSingleRays rays continues ray by ray
// (Bvh4::traverse_leaves from that node). Instanced meshes use it for the packets of primary
// rays that reach them.
#pragma once

#include <algorithm>

#include "render/ray/bvh4.hpp"
#include "render/ray/bvh_packet.hpp"

namespace imgtool::render {

// The float slab entry distance of ray i into the box (lo, hi) (Bvh::slab's operations).
inline float pre_entry(const RayPacket& pk, const float lo[3], const float hi[3], int i) {
    float t = pk.pre[i].tminf;
    for (int a = 0; a < 3; ++a) {
        const float t0 = (lo[a] - pk.pre[i].of[a]) * pk.pre[i].idf[a], t1 = (hi[a] - pk.pre[i].of[a]) * pk.pre[i].idf[a];
        t = std::max(t, std::min(t0, t1));
    }
    return t;
}

// leaf(i, child, count): tests leaf (child, count as stored) for ray i, lowering pk.best[i];
// true on a hit. single(i, node): ray i alone through the subtree of 4-wide node `node`.
template <class Leaf, class Single>
void bvh4_traverse_packet(const Bvh4& bvh, RayPacket& pk, Stats& stats, Leaf&& leaf, Single&& single) {
    if (bvh.empty() || pk.n == 0) return;
    struct Entry {
        std::uint32_t node;
        int first, last;
    };
    Entry stack[256];
    int sp = 0;
    Entry cur{0, 0, pk.n - 1};
    for (;;) {
        const Bvh4Node& n = bvh.node(cur.node);
        Entry inner[4];
        float key[4];
        int k = 0;
        for (int c = 0; c < 4; ++c) {
            if (!(n.valid >> c & 1)) continue;
            ++stats.node_visits;
            const float lo[3] = {n.lo[0][c], n.lo[1][c], n.lo[2][c]};
            const float hi[3] = {n.hi[0][c], n.hi[1][c], n.hi[2][c]};
            int first = cur.first, last = cur.last;
            if (!detail::packet_enters(lo, hi, pk, first, last)) continue;
            if (n.count[c] > 0) {
                bool any = false;
                for (int g = first >> 2; g <= last >> 2; ++g) {
                    unsigned m = pk.enter4(lo, hi, g) &
                                 detail::lanes(g == first >> 2 ? first & 3 : 0, g == last >> 2 ? last & 3 : 3);
                    while (m) {
                        const int i = 4 * g + __builtin_ctz(m);
                        m &= m - 1;
                        if (leaf(i, n.child[c], std::uint32_t(n.count[c]))) {
                            pk.update_bound(i);
                            any = true;
                        }
                    }
                }
                if (any) pk.update_max_best();
            } else if (last - first < kPacketSingleRays) {
                for (int i = first; i <= last; ++i) single(i, n.child[c]);
                pk.update_max_best();
            } else {
                // Entry distance of the range's first ray (it enters: packet_enters starts there).
                float t = pre_entry(pk, lo, hi, first);
                int j = k++;
                while (j > 0 && key[j - 1] < t) {  // descending: the nearest ends up last
                    inner[j] = inner[j - 1];
                    key[j] = key[j - 1];
                    --j;
                }
                inner[j] = {n.child[c], first, last};
                key[j] = t;
            }
        }
        if (k > 0) {
            for (int j = 0; j + 1 < k; ++j) stack[sp++] = inner[j];
            cur = inner[k - 1];
            continue;
        }
        if (sp == 0) return;
        cur = stack[--sp];
    }
}

}  // namespace imgtool::render
