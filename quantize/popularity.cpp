// Popularity palette (Heckbert 1982, §3): the most frequent colours of a reduced colour cube.
#include <algorithm>
#include <map>

#include "quantize/palette_methods.hpp"

namespace imgtool::quantize {

std::vector<Point> popularity_centres(const ColorHistogram& h, const WeightedPoints& pts, int n) {
    // Cell key: 5 bits of R, G, B and 4 of A (alpha constant 255 without an alpha channel).
    struct Cell {
        double weight = 0;
        double sum[4] = {0, 0, 0, 0};
    };
    std::map<std::uint32_t, Cell> cells;
    for (std::size_t i = 0; i < h.size(); ++i) {
        const Rgba8 c = unpack_key(h.keys[i]);
        const std::uint32_t key = std::uint32_t(c.r >> 3) << 14 | std::uint32_t(c.g >> 3) << 9 |
                                  std::uint32_t(c.b >> 3) << 4 | std::uint32_t(c.a >> 4);
        Cell& cell = cells[key];
        const double w = pts.weights[i];
        cell.weight += w;
        for (int k = 0; k < 4; ++k) cell.sum[k] += w * pts.points[i][k];
    }
    std::vector<std::pair<double, std::uint32_t>> order;
    order.reserve(cells.size());
    for (const auto& [key, cell] : cells) order.emplace_back(cell.weight, key);
    // Most pixels first; equal counts by ascending cell key.
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
        return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    if (int(order.size()) > n) order.resize(std::size_t(n));
    std::vector<Point> centres;
    for (const auto& [w, key] : order) {
        const Cell& cell = cells[key];
        Point p;
        for (int k = 0; k < 4; ++k) p[k] = float(cell.sum[k] / cell.weight);
        centres.push_back(p);
    }
    return centres;
}

}  // namespace imgtool::quantize
