// Octree as in the course: the scene's bounding cube is split into eight octants recursively
// while a cell holds more than `max_leaf` primitives (up to `max_depth` levels); a primitive is
// listed in every leaf its bounding box overlaps. Traversal visits the children a ray enters,
// nearest first, and stops descending into cells beyond the nearest hit found so far.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "render/scene/ray.hpp"
#include "render/scene/scene.hpp"
#include "render/ray/shapes.hpp"
#include "render/ray/stats.hpp"

namespace imgtool::render {

class Octree {
public:
    struct Node {
        Aabb bounds;
        std::int32_t first_child = -1;  // index of 8 consecutive children, -1 for a leaf
        std::uint32_t begin = 0, end = 0;  // leaf: range in items_
    };

    Octree(const std::vector<PrimRef>& prims, const std::vector<Aabb>& bounds, int max_leaf = 8,
           int max_depth = 8);
    const std::vector<Node>& nodes() const { return nodes_; }
    std::size_t references() const { return items_.size(); }

    template <class Test>
    bool traverse(const Ray& ray, const RayPre& pre, double& best, bool any, Stats& stats,
                  Test&& test) const {
        if (nodes_.empty()) return false;
        bool found = false;
        std::uint32_t stack[8 * 16 + 8];
        int sp = 0;
        stack[sp++] = 0;
        double t0;
        while (sp > 0) {
            const Node& n = nodes_[stack[--sp]];
            ++stats.node_visits;
            if (!slab_test(n.bounds, ray, pre, best, t0)) continue;
            if (n.first_child < 0) {
                for (std::uint32_t i = n.begin; i < n.end; ++i) {
                    if (test(items_[i])) {
                        found = true;
                        if (any) return true;
                    }
                }
                continue;
            }
            // Children the ray enters, pushed far-to-near so the nearest is popped first.
            std::pair<double, std::uint32_t> order[8];
            int k = 0;
            for (int c = 0; c < 8; ++c) {
                std::uint32_t ci = std::uint32_t(n.first_child + c);
                double tc;
                if (slab_test(nodes_[ci].bounds, ray, pre, best, tc)) order[k++] = {tc, ci};
            }
            // Insertion sort by entry distance, far first (at most 8 entries).
            for (int i = 1; i < k; ++i) {
                for (int j = i; j > 0 && order[j - 1].first < order[j].first; --j)
                    std::swap(order[j - 1], order[j]);
            }
            for (int i = 0; i < k; ++i) stack[sp++] = order[i].second;
        }
        return found;
    }

private:
    void build(const std::vector<PrimRef>& prims, const std::vector<Aabb>& bounds,
               std::uint32_t node, std::vector<std::uint32_t> ids, int depth);
    int max_leaf_, max_depth_;
    std::vector<Node> nodes_;
    std::vector<PrimRef> items_;
};

}  // namespace imgtool::render
