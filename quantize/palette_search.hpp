// Exact nearest palette entry: a k-d tree over the entries' points (Friedman, Bentley & Finkel
// 1977: split on the axis of largest spread at the median, buckets of ≤ 4 entries, branch and
// bound), and ColorMapper, a direct-mapped cache in front of it for 8-bit colours, so a photo
// asks the tree once per distinct colour rather than once per pixel.
#pragma once

#include <cstdint>
#include <vector>

#include "quantize/color_space_map.hpp"

namespace imgtool::quantize {

class PaletteSearch {
public:
    explicit PaletteSearch(std::vector<Point> entries);
    // Index of the entry with the smallest squared distance; the lowest index among equals.
    int nearest(const Point& p) const;
    // The same by scanning every entry (for tests and tiny palettes).
    int nearest_by_scan(const Point& p) const;
    const std::vector<Point>& entries() const { return entries_; }

private:
    struct Node {
        int axis = -1;  // -1: leaf holding order_[begin, end)
        float split = 0;
        int begin = 0, end = 0;
        int left = -1, right = -1;
    };
    int build(int begin, int end);
    void search(int node, const Point& p, int& best, float& best_d) const;

    std::vector<Point> entries_;
    std::vector<int> order_;
    std::vector<Node> nodes_;
};

// Maps 8-bit colours to palette indices: point of the colour in the space, nearest entry.
// Not thread-safe (the cache); give each thread its own copy.
class ColorMapper {
public:
    ColorMapper(const PaletteSearch& search, const SpaceMap& space);
    int map(Rgba8 c);

private:
    const PaletteSearch* search_;
    const SpaceMap* space_;
    std::vector<std::uint64_t> cache_;  // 0 = empty, else key << 32 | 1 << 31 | index
};

}  // namespace imgtool::quantize
