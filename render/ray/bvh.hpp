// Bounding volume hierarchy over the bounded primitives of a scene, built top-down with the
// binned surface area heuristic (Wald 2007: 16 bins of centroids per axis, cost
// C = C_trav + Σ A(child)/A(parent)·N(child)·C_isect), stored flattened in depth-first order
// (the left child follows its parent, the node holds the right child's index), traversed
// front-to-back with the nearer child first; occlusion queries stop at the first hit.
// Node boxes are stored in float (32-byte nodes), rounded outwards so they still contain their
// primitives; the slab test runs in float with a conservative exit bound. After the build the
// nodes are laid out so that the two children of a node are adjacent and share one 64-byte
// cache line (both are tested together), in depth-first order of the pairs.
#pragma once

#include <cstdint>
#include <new>
#include <vector>

#include "render/scene/ray.hpp"
#include "render/scene/scene.hpp"
#include "render/ray/stats.hpp"

namespace imgtool::render {

struct RayPacket;

struct BvhNode {
    float lo[3], hi[3];
    std::uint32_t offset = 0;  // leaf: first primitive; inner: index of the first of its two children
    std::uint16_t count = 0;   // primitives in a leaf; 0 for inner nodes
    std::uint8_t axis = 0;     // split axis of an inner node
};

// Allocator for cache-line-aligned arrays (a sibling pair of nodes fills one line).
template <class T, std::size_t Align>
struct AlignedAllocator {
    using value_type = T;
    AlignedAllocator() = default;
    template <class U>
    AlignedAllocator(const AlignedAllocator<U, Align>&) {}
    T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(Align))); }
    void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(Align)); }
    template <class U>
    struct rebind {
        using other = AlignedAllocator<U, Align>;
    };
    friend bool operator==(const AlignedAllocator&, const AlignedAllocator&) { return true; }
};

struct BvhOptions {
    int bins = 16;
    int max_leaf = 4;
    double traversal_cost = 1.0, intersection_cost = 1.0;
    // Threads of the build (≤ 0: all cores): the two subtrees of a large node (≥ 32768
    // primitives, in the top four levels) are built at once into their own node arrays and
    // spliced in depth-first order, so the tree is the same for any count.
    int threads = 0;
    // Primitives a leaf test handles at once (render/ray/triangle_pack.hpp: 4): the SAH counts
    // a leaf's and a child's cost in blocks of this many (Wald et al. 2014, Embree §4.2).
    int leaf_block = 1;
};

class Bvh {
public:
    // Builds over `prims` with their bounds; the primitives are reordered into leaf order.
    void build(std::vector<PrimRef> prims, const std::vector<Aabb>& bounds,
               const BvhOptions& options = {});
    using NodeArray = std::vector<BvhNode, AlignedAllocator<BvhNode, 64>>;
    const NodeArray& nodes() const { return nodes_; }
    const std::vector<PrimRef>& prims() const { return prims_; }
    bool empty() const { return nodes_.empty(); }
    int depth() const { return depth_; }

    // Calls test(leaf_position) — an index into prims() — for every primitive in a leaf whose box the ray enters before `best`
    // (test lowers best itself); nearer children first. `any` stops at the first true.
    // `start` begins the traversal at a subtree (a packet's single-ray fallback).
    template <class Test>
    bool traverse(const Ray& ray, const RayPre& pre, double& best, bool any, Stats& stats,
                  Test&& test, std::uint32_t start = 0) const;

    // Packet traversal (render/ray/bvh_packet.hpp): test(i, leaf_position) tests ray i of
    // the packet (lowering packet.best[i]); single(i, node) continues ray i alone from `node`.
    template <class Test, class Single>
    void traverse_packet(RayPacket& packet, Stats& stats, Test&& test, Single&& single) const;

    // Float slab test against a node (RayPre's float origin and inverse direction); the exit
    // distance is enlarged by 1 + 2^-20 so rounding never culls a box the ray touches.
    static bool slab(const BvhNode& n, const RayPre& pre, double best, float& t_enter) {
        const float bx = best > 3e38 ? INFINITY : float(best) * (1 + 0x1p-20f);
        float t0x = (n.lo[0] - pre.of[0]) * pre.idf[0], t1x = (n.hi[0] - pre.of[0]) * pre.idf[0];
        float t0y = (n.lo[1] - pre.of[1]) * pre.idf[1], t1y = (n.hi[1] - pre.of[1]) * pre.idf[1];
        float t0z = (n.lo[2] - pre.of[2]) * pre.idf[2], t1z = (n.hi[2] - pre.of[2]) * pre.idf[2];
        float lo = std::max(std::max(std::min(t0x, t1x), std::min(t0y, t1y)), std::max(std::min(t0z, t1z), pre.tminf));
        float hi = std::min(std::min(std::max(t0x, t1x), std::max(t0y, t1y)), std::min(std::max(t0z, t1z), bx));
        t_enter = lo;
        return lo <= hi * (1 + 0x1p-20f);
    }

private:
    // Builds the subtree of idx[lo, hi) at the end of `out` (its root first; inner nodes hold
    // their right child's index in `out`); the deepest level reached goes to max_depth.
    static std::uint32_t build_node(std::vector<std::uint32_t>& idx, std::size_t lo, std::size_t hi,
                                    const std::vector<Aabb>& bounds, const std::vector<Vec3>& centers,
                                    const BvhOptions& options, int depth, NodeArray& out, int& max_depth);
    void pair_layout();
    NodeArray nodes_;
    std::vector<PrimRef> prims_;
    std::vector<PrimRef> input_;
    int depth_ = 0;
};

}  // namespace imgtool::render

#include "render/ray/shapes.hpp"

namespace imgtool::render {

template <class Test>
bool Bvh::traverse([[maybe_unused]] const Ray& ray, const RayPre& pre, double& best, bool any, Stats& stats,
                   Test&& test, std::uint32_t start) const {
    if (nodes_.empty()) return false;
    std::uint32_t stack[128];
    int sp = 0;
    std::uint32_t cur = start;
    bool found = false;
    float t0;
    ++stats.node_visits;
    if (!slab(nodes_[cur], pre, best, t0)) return false;
    for (;;) {
        const BvhNode& n = nodes_[cur];
        if (n.count > 0) {
            for (std::uint32_t i = 0; i < n.count; ++i) {
                if (test(n.offset + i)) {
                    found = true;
                    if (any) return true;
                }
            }
        } else {
            // Near child first: the left child holds the smaller coordinates on `axis`.
            std::uint32_t first = n.offset, second = n.offset + 1;
            if (pre.neg[n.axis]) std::swap(first, second);
            float ta, tb;
            stats.node_visits += 2;
            bool ha = slab(nodes_[first], pre, best, ta);
            bool hb = slab(nodes_[second], pre, best, tb);
            if (ha && hb) {
                if (tb < ta) std::swap(first, second);
                stack[sp++] = second;
                cur = first;
                continue;
            }
            if (ha) { cur = first; continue; }
            if (hb) { cur = second; continue; }
        }
        // Pop, skipping nodes the (shortened) ray no longer reaches.
        for (;;) {
            if (sp == 0) return found;
            cur = stack[--sp];
            ++stats.node_visits;
            if (slab(nodes_[cur], pre, best, t0)) break;
        }
    }
}

}  // namespace imgtool::render
