// The distinct colours of a histogram as weighted points of the distance space.
#include <algorithm>

#include "quantize/palette_methods.hpp"

namespace imgtool::quantize {

WeightedPoints to_points(const ColorHistogram& h, const SpaceMap& space) {
    WeightedPoints w;
    w.points.resize(h.size());
    w.weights.resize(h.size());
    for (std::size_t i = 0; i < h.size(); ++i) {
        w.points[i] = space.to_point(unpack_key(h.keys[i]));
        w.weights[i] = float(h.counts[i]);
    }
    return w;
}

}  // namespace imgtool::quantize

namespace imgtool::quantize {

WeightedPoints reduce_points(const ColorHistogram& h, const WeightedPoints& pts, int bits) {
    const int shift = 8 - bits;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> cells(h.size());
    for (std::size_t i = 0; i < h.size(); ++i) {
        const Rgba8 c = unpack_key(h.keys[i]);
        const std::uint32_t cell = std::uint32_t(c.r >> shift) << (3 * bits) |
                                   std::uint32_t(c.g >> shift) << (2 * bits) |
                                   std::uint32_t(c.b >> shift) << bits | std::uint32_t(c.a >> shift);
        cells[i] = {cell, std::uint32_t(i)};
    }
    std::sort(cells.begin(), cells.end());
    WeightedPoints out;
    for (std::size_t i = 0; i < cells.size();) {
        double sum[4] = {0, 0, 0, 0}, w = 0;
        std::size_t j = i;
        for (; j < cells.size() && cells[j].first == cells[i].first; ++j) {
            const std::uint32_t k = cells[j].second;
            const double wk = pts.weights[k];
            w += wk;
            for (int d = 0; d < 4; ++d) sum[d] += wk * pts.points[k][d];
        }
        Point p;
        for (int d = 0; d < 4; ++d) p[d] = float(sum[d] / w);
        out.points.push_back(p);
        out.weights.push_back(float(w));
        i = j;
    }
    return out;
}

}  // namespace imgtool::quantize
