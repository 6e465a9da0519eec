// Octree palette (Gervautz & Purgathofer, "A simple method for color quantization: octree
// quantization", 1988). Level l of the tree (root = 0) branches on bit 7 − l of R, G, B (and A
// for RGBA images: 16 children), so a leaf at level 8 is one distinct colour.
#include <algorithm>

#include "quantize/palette_methods.hpp"

namespace imgtool::quantize {

namespace {

struct Node {
    double sum[4] = {0, 0, 0, 0};
    double weight = 0;
    std::uint32_t first_child = 0;  // index into the child table; 0 = none (a leaf)
    int level = 0;
    bool leaf = false;
};

}  // namespace

std::vector<Point> octree_centres(const ColorHistogram& h, const WeightedPoints& pts, int n) {
    if (h.size() == 0 || n <= 0) return {};
    const int fanout = h.has_alpha ? 16 : 8;
    std::vector<Node> nodes(1);
    // children[first_child + i] = node index (0 = absent; node 0 is the root, never a child).
    std::vector<std::uint32_t> children(1, 0);
    std::size_t leaves = 0;
    for (std::size_t i = 0; i < h.size(); ++i) {
        const Rgba8 c = unpack_key(h.keys[i]);
        const double w = pts.weights[i];
        std::uint32_t at = 0;
        for (int level = 0;; ++level) {
            Node& node = nodes[at];
            node.weight += w;
            for (int k = 0; k < 4; ++k) node.sum[k] += w * pts.points[i][k];
            if (level == 8) {
                if (!node.leaf) ++leaves;
                node.leaf = true;
                break;
            }
            const int bit = 7 - level;
            int slot = ((c.r >> bit) & 1) << 2 | ((c.g >> bit) & 1) << 1 | ((c.b >> bit) & 1);
            if (fanout == 16) slot = slot << 1 | ((c.a >> bit) & 1);
            if (node.first_child == 0) {
                const auto first = std::uint32_t(children.size());
                nodes[at].first_child = first;
                children.resize(children.size() + std::size_t(fanout), 0);
            }
            const std::uint32_t ci = nodes[at].first_child + std::uint32_t(slot);
            if (children[ci] == 0) {
                children[ci] = std::uint32_t(nodes.size());
                Node child;
                child.level = level + 1;
                nodes.push_back(child);
            }
            at = children[ci];
        }
    }
    // Reduce: deepest level first; within a level the node with the fewest pixels first (ties by
    // creation order). After level l + 1 is fully reduced, every node of level l is reducible.
    std::vector<std::vector<std::uint32_t>> by_level(8);
    for (std::uint32_t i = 0; i < nodes.size(); ++i)
        if (!nodes[i].leaf) by_level[std::size_t(nodes[i].level)].push_back(i);
    for (int level = 7; level >= 0 && leaves > std::size_t(n); --level) {
        auto& list = by_level[std::size_t(level)];
        std::stable_sort(list.begin(), list.end(), [&](std::uint32_t a, std::uint32_t b) {
            return nodes[a].weight < nodes[b].weight;
        });
        for (std::uint32_t id : list) {
            if (leaves <= std::size_t(n)) break;
            Node& node = nodes[id];
            std::size_t kids = 0;
            for (int s = 0; s < fanout; ++s) {
                std::uint32_t& child = children[node.first_child + std::uint32_t(s)];
                if (child) ++kids;
                child = 0;
            }
            node.leaf = true;
            node.first_child = 0;
            leaves -= kids - 1;
        }
    }
    // Leaves in depth-first order (deterministic).
    std::vector<Point> centres;
    std::vector<std::uint32_t> stack{0};
    while (!stack.empty()) {
        const std::uint32_t id = stack.back();
        stack.pop_back();
        const Node& node = nodes[id];
        if (node.leaf) {
            Point p;
            for (int k = 0; k < 4; ++k) p[k] = float(node.sum[k] / node.weight);
            centres.push_back(p);
            continue;
        }
        for (int s = fanout - 1; s >= 0; --s) {
            const std::uint32_t child = children[node.first_child + std::uint32_t(s)];
            if (child) stack.push_back(child);
        }
    }
    return centres;
}

}  // namespace imgtool::quantize
