// Binned SAH BVH construction (see bvh.hpp).
#include "render/ray/bvh.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "color/core/parallel.hpp"

namespace imgtool::render {

namespace {
constexpr int kMaxBins = 32;
constexpr int kMaxDepth = 100;  // traversal stack holds 128 entries
constexpr std::size_t kParallelMin = 32768;  // primitives of a node whose subtrees build at once
constexpr int kParallelLevels = 4;
}  // namespace

void Bvh::build(std::vector<PrimRef> prims, const std::vector<Aabb>& bounds,
                const BvhOptions& options) {
    nodes_.clear();
    prims_.clear();
    depth_ = 0;
    if (prims.empty()) return;
    input_ = std::move(prims);
    std::vector<Vec3> centers(bounds.size());
    for (std::size_t i = 0; i < bounds.size(); ++i) centers[i] = bounds[i].center();
    std::vector<std::uint32_t> idx(input_.size());
    std::iota(idx.begin(), idx.end(), 0u);
    nodes_.reserve(2 * input_.size());
    build_node(idx, 0, idx.size(), bounds, centers, options, 1, nodes_, depth_);
    prims_.reserve(idx.size());
    for (std::uint32_t i : idx) prims_.push_back(input_[i]);
    input_.clear();
    input_.shrink_to_fit();
    pair_layout();
}

void Bvh::pair_layout() {
    // The build leaves the left child right after its parent and stores the right child's
    // index. Re-emit the tree as: root, one unused slot (so that pairs start at even indices,
    // i.e. on 64-byte boundaries), then each node's two children side by side, pairs in
    // depth-first order so that a subtree stays contiguous.
    NodeArray out;
    out.reserve(nodes_.size() + 1);
    out.push_back(nodes_[0]);
    out.push_back(BvhNode{});
    struct Item {
        std::uint32_t old_index, new_index;
    };
    std::vector<Item> stack{{0, 0}};
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        const BvhNode& n = nodes_[it.old_index];
        if (n.count > 0) continue;
        const std::uint32_t left = it.old_index + 1, right = n.offset;
        const std::uint32_t c = std::uint32_t(out.size());
        out.push_back(nodes_[left]);
        out.push_back(nodes_[right]);
        out[it.new_index].offset = c;
        // Right pushed first so the left subtree's pairs come next.
        stack.push_back({right, c + 1});
        stack.push_back({left, c});
    }
    nodes_ = std::move(out);
}

std::uint32_t Bvh::build_node(std::vector<std::uint32_t>& idx, std::size_t lo, std::size_t hi,
                              const std::vector<Aabb>& bounds, const std::vector<Vec3>& centers,
                              const BvhOptions& options, int depth, NodeArray& nodes_, int& depth_) {
    depth_ = std::max(depth_, depth);
    const std::uint32_t me = std::uint32_t(nodes_.size());
    nodes_.emplace_back();
    Aabb box, cbox;
    for (std::size_t i = lo; i < hi; ++i) {
        box.extend(bounds[idx[i]]);
        cbox.extend(centers[idx[i]]);
    }
    for (int k = 0; k < 3; ++k) {
        // Outward rounding to float: the stored box contains the double box.
        float l = float(box.lo[k]), h = float(box.hi[k]);
        if (double(l) > box.lo[k]) l = std::nextafter(l, -INFINITY);
        if (double(h) < box.hi[k]) h = std::nextafter(h, INFINITY);
        nodes_[me].lo[k] = l;
        nodes_[me].hi[k] = h;
    }
    const std::size_t n = hi - lo;
    auto make_leaf = [&] {
        nodes_[me].offset = std::uint32_t(lo);
        nodes_[me].count = std::uint16_t(n);
        return me;
    };
    if (n <= std::size_t(options.max_leaf) || depth >= kMaxDepth) {
        if (n <= 65535) return make_leaf();
    }
    // Binned SAH: for each axis, bin centroids into `bins` buckets, sweep the bucket
    // boundaries and keep the cheapest split.
    const int bins = std::clamp(options.bins, 2, kMaxBins);
    // Leaves tested `leaf_block` primitives at once cost per block: ⌈N / leaf_block⌉.
    const std::size_t block = std::size_t(std::max(1, options.leaf_block));
    auto blocks = [block](std::size_t count) { return double((count + block - 1) / block); };
    double best_cost = INFINITY;
    int best_axis = -1, best_split = 0;
    Vec3 ext = cbox.extent();
    for (int axis = 0; axis < 3; ++axis) {
        if (!(ext[axis] > 0)) continue;
        Aabb bin_box[kMaxBins];
        std::size_t bin_count[kMaxBins] = {};
        const double scale = bins / ext[axis];
        for (std::size_t i = lo; i < hi; ++i) {
            int b = std::min(bins - 1, int((centers[idx[i]][axis] - cbox.lo[axis]) * scale));
            bin_box[b].extend(bounds[idx[i]]);
            ++bin_count[b];
        }
        // Right-to-left sweep for the right side's areas, then left-to-right.
        double right_area[kMaxBins];
        std::size_t right_count[kMaxBins];
        Aabb acc;
        std::size_t cnt = 0;
        for (int b = bins - 1; b > 0; --b) {
            acc.extend(bin_box[b]);
            cnt += bin_count[b];
            right_area[b] = acc.area();
            right_count[b] = cnt;
        }
        acc = Aabb{};
        cnt = 0;
        for (int b = 1; b < bins; ++b) {
            acc.extend(bin_box[b - 1]);
            cnt += bin_count[b - 1];
            if (cnt == 0 || right_count[b] == 0) continue;
            double cost = acc.area() * blocks(cnt) + right_area[b] * blocks(right_count[b]);
            if (cost < best_cost) {
                best_cost = cost;
                best_axis = axis;
                best_split = b;
            }
        }
    }
    const double parent_area = box.area();
    const double split_cost =
        options.traversal_cost +
        (parent_area > 0 ? options.intersection_cost * best_cost / parent_area : INFINITY);
    const double leaf_cost = options.intersection_cost * blocks(n);
    if (best_axis < 0 || (split_cost >= leaf_cost && n <= std::size_t(options.max_leaf) * 4)) {
        if (n <= 65535 && (best_axis < 0 || n <= 16)) return make_leaf();
    }
    std::size_t mid;
    if (best_axis >= 0) {
        const double scale = bins / ext[best_axis];
        auto it = std::partition(idx.begin() + lo, idx.begin() + hi, [&](std::uint32_t i) {
            int b = std::min(bins - 1, int((centers[i][best_axis] - cbox.lo[best_axis]) * scale));
            return b < best_split;
        });
        mid = std::size_t(it - idx.begin());
    } else {
        // All centroids coincide: split the list in half.
        best_axis = 0;
        mid = lo + n / 2;
    }
    if (mid == lo || mid == hi) mid = lo + n / 2;
    nodes_[me].axis = std::uint8_t(best_axis);
    nodes_[me].count = 0;
    if (n >= kParallelMin && depth <= kParallelLevels && resolve_threads(options.threads) > 1) {
        // Both subtrees at once, each into its own array, then spliced: left at me + 1, right
        // after it, the inner nodes' right-child indices moved by where their array landed.
        NodeArray sub[2];
        int sub_depth[2] = {depth_, depth_};
        const std::size_t range[3] = {lo, mid, hi};
        parallel_for(2, options.threads, 1, [&](std::size_t b, std::size_t) {
            sub[b].reserve(2 * (range[b + 1] - range[b]));
            build_node(idx, range[b], range[b + 1], bounds, centers, options, depth + 1, sub[b], sub_depth[b]);
        });
        std::uint32_t base[2];
        for (int b = 0; b < 2; ++b) {
            base[b] = std::uint32_t(nodes_.size());
            for (BvhNode node : sub[b]) {
                if (node.count == 0) node.offset += base[b];
                nodes_.push_back(node);
            }
            depth_ = std::max(depth_, sub_depth[b]);
        }
        nodes_[me].offset = base[1];
        return me;
    }
    build_node(idx, lo, mid, bounds, centers, options, depth + 1, nodes_, depth_);
    std::uint32_t right = build_node(idx, mid, hi, bounds, centers, options, depth + 1, nodes_, depth_);
    nodes_[me].offset = right;
    return me;
}

}  // namespace imgtool::render
