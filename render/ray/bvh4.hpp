// A 4-wide BVH for single rays, collapsed from the binary SAH BVH (render/ray/bvh.hpp): every
// node holds up to four child boxes in structure-of-arrays form, so one ray is tested against
// all four with SSE (part of the x86-64 baseline, so no CPU detection is needed) — half the
// tree depth and a quarter of the box tests' instructions of the binary traversal.
// Collapse (as in Wald, Benthin, Boulos 2008, "Getting rid of packets"): starting from a
// binary node's two children, repeatedly open the inner child of largest surface area until
// the node has four children or only leaves. Leaves are the binary tree's leaves, so the
// primitive order (Bvh::prims()) is shared. Traversal visits the entered children nearest
// first and skips stacked entries whose entry distance is beyond the current nearest hit.
// Portable path: the binary BVH's scalar traversal; tests require both to find the same hits.
#pragma once

#include <emmintrin.h>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "render/ray/bvh.hpp"

namespace imgtool::render {

struct alignas(64) Bvh4Node {
    float lo[3][4], hi[3][4];  // [axis][child]; unused slots are masked out by `valid`
    std::uint32_t child[4];    // inner: node index; leaf: first primitive (Bvh::prims())
    std::uint16_t count[4];    // leaf: primitive count; 0: inner node
    std::uint32_t valid = 0;   // bit i: slot i holds a child
};

class Bvh4 {
public:
    // `map`: keep from_binary() (the packets' single-ray fallback needs it; an instanced mesh's
    // BVH, traversed by single rays only, does not, and drops the binary tree after this).
    void build(const Bvh& binary, bool map = true);
    bool empty() const { return nodes_.empty(); }
    const Bvh4Node& node(std::uint32_t i) const { return nodes_[i]; }
    std::size_t size() const { return nodes_.size(); }
    std::size_t bytes() const {
        return nodes_.capacity() * sizeof(nodes_[0]) + from_binary_.capacity() * sizeof(std::uint32_t);
    }

    // Calls test(leaf_position) for the primitives of every leaf the ray enters before `best`
    // (test lowers best); `any` stops at the first true.
    // `start` begins at a subtree (its children are tested, not its own box).
    // Scalar = true: the four slab tests one after another in scalar code (the portable twin
    // that tests compare the SSE path with: the same operations, so the same hits).
    template <bool Scalar = false, class Test>
    bool traverse(const RayPre& pre, double& best, bool any, Stats& stats, Test&& test,
                  std::uint32_t start = 0) const {
        return traverse_leaves<Scalar>(pre, best, any, stats, [&](std::uint32_t first, std::uint32_t count) {
            bool found = false;
            for (std::uint32_t i = 0; i < count; ++i) {
                if (test(first + i)) {
                    found = true;
                    if (any) return true;
                }
            }
            return found;
        }, start);
    }
    // The same with one call per leaf: leaf(child, count) tests the leaf's primitives (child and
    // count as stored, see for_each_leaf) and returns whether it found a hit (lowering best).
    template <bool Scalar = false, class Leaf>
    bool traverse_leaves(const RayPre& pre, double& best, bool any, Stats& stats, Leaf&& leaf,
                         std::uint32_t start = 0) const;
    // Calls f(child, count) for every leaf slot, in node order; f may rewrite child (e.g. to the
    // index of the leaf's first triangle pack).
    template <class F>
    void for_each_leaf(F&& f) {
        for (Bvh4Node& n : nodes_)
            for (int i = 0; i < 4; ++i)
                if ((n.valid >> i & 1) && n.count[i] > 0) f(n.child[i], std::uint32_t(n.count[i]));
    }

    // The slab tests of node n's four boxes in scalar code: bit i of the result is set when the
    // ray enters box i before `bound` (and slot i is valid); tn[i] is its entry distance.
    static unsigned slab4_scalar(const Bvh4Node& n, const RayPre& pre, float bound, float tn[4]) {
        unsigned mask = 0;
        for (int i = 0; i < 4; ++i) {
            const float t0x = (n.lo[0][i] - pre.of[0]) * pre.idf[0], t1x = (n.hi[0][i] - pre.of[0]) * pre.idf[0];
            const float t0y = (n.lo[1][i] - pre.of[1]) * pre.idf[1], t1y = (n.hi[1][i] - pre.of[1]) * pre.idf[1];
            const float t0z = (n.lo[2][i] - pre.of[2]) * pre.idf[2], t1z = (n.hi[2][i] - pre.of[2]) * pre.idf[2];
            const float lo = std::max(std::max(std::min(t0x, t1x), std::min(t0y, t1y)),
                                      std::max(std::min(t0z, t1z), pre.tminf));
            const float hi = std::min(std::min(std::max(t0x, t1x), std::max(t0y, t1y)),
                                      std::min(std::max(t0z, t1z), bound));
            tn[i] = lo;
            if (lo <= hi * (1 + 0x1p-20f)) mask |= 1u << i;
        }
        return mask & n.valid;
    }

    // The 4-wide node made from binary node `binary_node`, or kNone when the collapse opened
    // that node (it has no 4-wide counterpart).
    static constexpr std::uint32_t kNone = 0xffffffffu;
    std::uint32_t from_binary(std::uint32_t binary_node) const { return from_binary_[binary_node]; }

private:
    std::uint32_t collapse(const Bvh& b, std::uint32_t node);
    std::vector<Bvh4Node, AlignedAllocator<Bvh4Node, 64>> nodes_;
    std::vector<std::uint32_t> from_binary_;
};

template <bool Scalar, class Leaf>
bool Bvh4::traverse_leaves(const RayPre& pre, double& best, bool any, Stats& stats, Leaf&& leaf_test,
                           std::uint32_t start) const {
    if (nodes_.empty()) return false;
    struct Entry {
        float t;
        std::uint32_t child;
        std::uint32_t count;
    };
    Entry stack[512];
    int sp = 0;
    bool found = false;
    const __m128 ox = _mm_set1_ps(pre.of[0]), oy = _mm_set1_ps(pre.of[1]), oz = _mm_set1_ps(pre.of[2]);
    const __m128 ix = _mm_set1_ps(pre.idf[0]), iy = _mm_set1_ps(pre.idf[1]), iz = _mm_set1_ps(pre.idf[2]);
    const __m128 tmin = _mm_set1_ps(pre.tminf);
    const __m128 widen = _mm_set1_ps(1 + 0x1p-20f);
    auto bound = [&] { return best > 3e38 ? INFINITY : float(best) * (1 + 0x1p-20f); };
    // Tests the primitives of a leaf; true when the query is answered (any-hit found).
    auto leaf = [&](std::uint32_t first, std::uint32_t count) {
        if (!leaf_test(first, count)) return false;
        found = true;
        return any;
    };
    std::uint32_t cur = start;  // its own box is the union of its children's
    for (;;) {
        const Bvh4Node& n = nodes_[cur];
        // 4-bit population count of the valid mask (no POPCNT in the x86-64 baseline).
        stats.node_visits += (0x4332322132212110ull >> (4 * n.valid)) & 0xf;
        alignas(16) float tn[4];
        unsigned mask;
        if constexpr (Scalar) {
            mask = slab4_scalar(n, pre, bound(), tn);
        } else {
        // Slab test of the four boxes (the same operations, in the same order, as Bvh::slab).
        const __m128 t0x = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.lo[0]), ox), ix);
        const __m128 t1x = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.hi[0]), ox), ix);
        const __m128 t0y = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.lo[1]), oy), iy);
        const __m128 t1y = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.hi[1]), oy), iy);
        const __m128 t0z = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.lo[2]), oz), iz);
        const __m128 t1z = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(n.hi[2]), oz), iz);
        // std::min(a, b) is _mm_min_ps(b, a) and std::max(a, b) is _mm_max_ps(b, a), also for NaN.
        const __m128 bx = _mm_set1_ps(bound());
        const __m128 near_xy = _mm_max_ps(_mm_min_ps(t1y, t0y), _mm_min_ps(t1x, t0x));
        const __m128 near_zt = _mm_max_ps(tmin, _mm_min_ps(t1z, t0z));
        const __m128 lo = _mm_max_ps(near_zt, near_xy);
        const __m128 far_xy = _mm_min_ps(_mm_max_ps(t1y, t0y), _mm_max_ps(t1x, t0x));
        const __m128 far_zb = _mm_min_ps(bx, _mm_max_ps(t1z, t0z));
        const __m128 hi = _mm_min_ps(far_zb, far_xy);
        mask = unsigned(_mm_movemask_ps(_mm_cmple_ps(lo, _mm_mul_ps(hi, widen)))) & n.valid;
        _mm_store_ps(tn, lo);
        }
        Entry next{0, 0, 0};
        bool have_next = false;
        if (mask) {
            int i = __builtin_ctz(mask);
            mask &= mask - 1;
            next = {tn[i], n.child[i], n.count[i]};
            // Further children: keep the nearest as `next` and push the others above the
            // entries of earlier nodes, sorted so that the nearer ones are popped first.
            const int base = sp;
            while (mask) {
                i = __builtin_ctz(mask);
                mask &= mask - 1;
                Entry e{tn[i], n.child[i], n.count[i]};
                if (e.t < next.t) std::swap(e, next);
                int j = sp++;
                while (j > base && stack[j - 1].t < e.t) {
                    stack[j] = stack[j - 1];
                    --j;
                }
                stack[j] = e;
            }
            have_next = true;
        }
        // Leaves are tested at once; inner nodes become the next node to test.
        for (;;) {
            if (have_next) {
                have_next = false;
                if (next.count == 0) {
                    cur = next.child;
                    break;
                }
                if (leaf(next.child, next.count)) return true;
            }
            if (sp == 0) return found;
            next = stack[--sp];
            if (next.t > bound()) continue;  // the ray has since hit something nearer
            have_next = true;
        }
    }
}

}  // namespace imgtool::render
