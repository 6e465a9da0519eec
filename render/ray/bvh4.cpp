// Collapse of the binary BVH into the 4-wide one (see bvh4.hpp).
#include "render/ray/bvh4.hpp"

#include <cmath>

namespace imgtool::render {

namespace {

double half_area(const BvhNode& n) {
    const double x = double(n.hi[0]) - n.lo[0], y = double(n.hi[1]) - n.lo[1], z = double(n.hi[2]) - n.lo[2];
    return x * y + y * z + z * x;
}

}  // namespace

void Bvh4::build(const Bvh& binary, bool map) {
    nodes_.clear();
    from_binary_.assign(binary.nodes().size(), kNone);
    if (!binary.empty()) {
        nodes_.reserve(binary.nodes().size() / 2 + 1);
        collapse(binary, 0);
    }
    nodes_.shrink_to_fit();  // the reserve is an upper bound
    if (!map) std::vector<std::uint32_t>().swap(from_binary_);
}

std::uint32_t Bvh4::collapse(const Bvh& b, std::uint32_t node) {
    const auto& bn = b.nodes();
    // The children of this 4-wide node, as binary node indices.
    std::uint32_t kids[4];
    int k = 0;
    if (bn[node].count > 0) {
        kids[k++] = node;  // a tree that is a single leaf
    } else {
        kids[k++] = bn[node].offset;
        kids[k++] = bn[node].offset + 1;
        while (k < 4) {
            int open = -1;
            double area = -1;
            for (int i = 0; i < k; ++i) {
                if (bn[kids[i]].count == 0 && half_area(bn[kids[i]]) > area) {
                    area = half_area(bn[kids[i]]);
                    open = i;
                }
            }
            if (open < 0) break;  // only leaves left
            const std::uint32_t first = bn[kids[open]].offset;
            kids[open] = first;
            kids[k++] = first + 1;
        }
    }
    const std::uint32_t me = std::uint32_t(nodes_.size());
    nodes_.emplace_back();
    from_binary_[node] = me;
    Bvh4Node n{};
    for (int i = 0; i < 4; ++i) {
        for (int a = 0; a < 3; ++a) {
            n.lo[a][i] = INFINITY;
            n.hi[a][i] = -INFINITY;
        }
        n.child[i] = 0;
        n.count[i] = 0;
    }
    for (int i = 0; i < k; ++i) {
        const BvhNode& c = bn[kids[i]];
        for (int a = 0; a < 3; ++a) {
            n.lo[a][i] = c.lo[a];
            n.hi[a][i] = c.hi[a];
        }
        n.valid |= 1u << i;
        if (c.count > 0) {
            n.child[i] = c.offset;
            n.count[i] = c.count;
        }
    }
    nodes_[me] = n;
    for (int i = 0; i < k; ++i) {
        if (bn[kids[i]].count == 0) {
            const std::uint32_t c = collapse(b, kids[i]);
            nodes_[me].child[i] = c;
        }
    }
    return me;
}

}  // namespace imgtool::render
