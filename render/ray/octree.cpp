// Octree construction (see octree.hpp).
#include "render/ray/octree.hpp"

#include <numeric>

namespace imgtool::render {

namespace {
bool overlaps(const Aabb& a, const Aabb& b) {
    return a.lo.x <= b.hi.x && a.hi.x >= b.lo.x && a.lo.y <= b.hi.y && a.hi.y >= b.lo.y &&
           a.lo.z <= b.hi.z && a.hi.z >= b.lo.z;
}
}  // namespace

Octree::Octree(const std::vector<PrimRef>& prims, const std::vector<Aabb>& bounds, int max_leaf,
               int max_depth)
    : max_leaf_(max_leaf), max_depth_(max_depth) {
    if (prims.empty()) return;
    Aabb all;
    for (const Aabb& b : bounds) all.extend(b);
    // A cube around the scene, so octants stay cubes.
    Vec3 c = all.center();
    double h = 0.5 * max_component(all.extent()) * (1 + 1e-9) + 1e-300;
    Node root;
    root.bounds = Aabb{c - Vec3(h), c + Vec3(h)};
    nodes_.push_back(root);
    std::vector<std::uint32_t> ids(prims.size());
    std::iota(ids.begin(), ids.end(), 0u);
    build(prims, bounds, 0, std::move(ids), 0);
}

void Octree::build(const std::vector<PrimRef>& prims, const std::vector<Aabb>& bounds,
                   std::uint32_t node, std::vector<std::uint32_t> ids, int depth) {
    if (ids.size() <= std::size_t(max_leaf_) || depth >= max_depth_) {
        nodes_[node].begin = std::uint32_t(items_.size());
        for (std::uint32_t i : ids) items_.push_back(prims[i]);
        nodes_[node].end = std::uint32_t(items_.size());
        return;
    }
    const Aabb box = nodes_[node].bounds;
    const Vec3 mid = box.center();
    const std::int32_t first = std::int32_t(nodes_.size());
    nodes_[node].first_child = first;
    for (int c = 0; c < 8; ++c) {
        Node child;
        for (int k = 0; k < 3; ++k) {
            bool upper = (c >> k) & 1;
            child.bounds.lo[k] = upper ? mid[k] : box.lo[k];
            child.bounds.hi[k] = upper ? box.hi[k] : mid[k];
        }
        nodes_.push_back(child);
    }
    for (int c = 0; c < 8; ++c) {
        std::vector<std::uint32_t> sub;
        const Aabb cb = nodes_[first + c].bounds;
        for (std::uint32_t i : ids)
            if (overlaps(bounds[i], cb)) sub.push_back(i);
        // A child that would hold all of its parent's primitives does not split them further
        // (large primitives overlapping every octant).
        const int next = sub.size() == ids.size() ? max_depth_ : depth + 1;
        build(prims, bounds, std::uint32_t(first + c), std::move(sub), next);
    }
}

}  // namespace imgtool::render
