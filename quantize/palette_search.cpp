#include "quantize/palette_search.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace imgtool::quantize {

namespace {
constexpr int kBucket = 4;
constexpr int kCacheBits = 16;
}  // namespace

PaletteSearch::PaletteSearch(std::vector<Point> entries) : entries_(std::move(entries)) {
    order_.resize(entries_.size());
    std::iota(order_.begin(), order_.end(), 0);
    if (!entries_.empty()) build(0, int(entries_.size()));
}

int PaletteSearch::build(int begin, int end) {
    const int id = int(nodes_.size());
    nodes_.push_back({});
    if (end - begin <= kBucket) {
        nodes_[std::size_t(id)].begin = begin;
        nodes_[std::size_t(id)].end = end;
        return id;
    }
    Point lo = entries_[std::size_t(order_[std::size_t(begin)])], hi = lo;
    for (int i = begin; i < end; ++i) {
        const Point& p = entries_[std::size_t(order_[std::size_t(i)])];
        for (int d = 0; d < 4; ++d) {
            lo[d] = std::min(lo[d], p[d]);
            hi[d] = std::max(hi[d], p[d]);
        }
    }
    int axis = 0;
    for (int d = 1; d < 4; ++d)
        if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
    const int mid = (begin + end) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](int a, int b) {
                         const float pa = entries_[std::size_t(a)][axis];
                         const float pb = entries_[std::size_t(b)][axis];
                         return pa < pb || (pa == pb && a < b);
                     });
    // Left: [begin, mid) with coordinates ≤ split; right: [mid, end) with coordinates ≥ split.
    const float split = entries_[std::size_t(order_[std::size_t(mid)])][axis];
    const int left = build(begin, mid);
    const int right = build(mid, end);
    Node& node = nodes_[std::size_t(id)];
    node.axis = axis;
    node.split = split;
    node.left = left;
    node.right = right;
    return id;
}

void PaletteSearch::search(int id, const Point& p, int& best, float& best_d) const {
    const Node& node = nodes_[std::size_t(id)];
    if (node.axis < 0) {
        for (int i = node.begin; i < node.end; ++i) {
            const int e = order_[std::size_t(i)];
            const float d = distance2(p, entries_[std::size_t(e)]);
            if (d < best_d || (d == best_d && e < best)) {
                best_d = d;
                best = e;
            }
        }
        return;
    }
    const float diff = p[node.axis] - node.split;
    const int near = diff < 0 ? node.left : node.right;
    const int far = diff < 0 ? node.right : node.left;
    search(near, p, best, best_d);
    // The far side can hold an entry no farther than best only if the plane is that close
    // (equal distance still visits it: ties go to the lowest index).
    if (diff * diff <= best_d) search(far, p, best, best_d);
}

int PaletteSearch::nearest(const Point& p) const {
    if (entries_.empty()) return -1;
    int best = std::numeric_limits<int>::max();
    float best_d = std::numeric_limits<float>::infinity();
    search(0, p, best, best_d);
    return best;
}

int PaletteSearch::nearest_by_scan(const Point& p) const {
    int best = -1;
    float best_d = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        const float d = distance2(p, entries_[i]);
        if (d < best_d) {
            best_d = d;
            best = int(i);
        }
    }
    return best;
}

ColorMapper::ColorMapper(const PaletteSearch& search, const SpaceMap& space)
    : search_(&search), space_(&space), cache_(std::size_t(1) << kCacheBits, 0) {}

int ColorMapper::map(Rgba8 c) {
    const std::uint32_t key = pack_key(c);
    const std::uint32_t slot = (key * 2654435761u) >> (32 - kCacheBits);  // Knuth's multiplicative hash
    const std::uint64_t v = cache_[slot];
    if (v != 0 && std::uint32_t(v >> 32) == key) return int(v & 0x7fffffff);
    const int index = search_->nearest(space_->to_point(c));
    cache_[slot] = std::uint64_t(key) << 32 | 0x80000000u | std::uint32_t(index);
    return index;
}

}  // namespace imgtool::quantize
