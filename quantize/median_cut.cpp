// Median cut (Heckbert, "Color image quantization for frame buffer display", SIGGRAPH 1982).
#include <algorithm>
#include <numeric>

#include "quantize/palette_methods.hpp"

namespace imgtool::quantize {

namespace {

struct Box {
    std::size_t begin = 0, end = 0;  // range of the index array
    double weight = 0;
    double sse = 0;  // Σ w |x − mean|²
    Point mean{};
    int axis = 0;  // longest axis
    bool splittable = false;
};

Box make_box(const WeightedPoints& pts, const std::vector<std::uint32_t>& idx, std::size_t b,
             std::size_t e) {
    Box box;
    box.begin = b;
    box.end = e;
    double sum[4] = {0, 0, 0, 0}, sq = 0;
    Point lo = pts.points[idx[b]], hi = lo;
    for (std::size_t i = b; i < e; ++i) {
        const Point& p = pts.points[idx[i]];
        const double w = pts.weights[idx[i]];
        box.weight += w;
        for (int c = 0; c < 4; ++c) {
            sum[c] += w * p[c];
            sq += w * double(p[c]) * p[c];
            lo[c] = std::min(lo[c], p[c]);
            hi[c] = std::max(hi[c], p[c]);
        }
    }
    double mean2 = 0, longest = -1;
    for (int c = 0; c < 4; ++c) {
        const double m = sum[c] / box.weight;
        box.mean[c] = float(m);
        mean2 += m * m;
        if (hi[c] - lo[c] > longest) {
            longest = hi[c] - lo[c];
            box.axis = c;
        }
    }
    box.sse = std::max(0.0, sq - box.weight * mean2);
    box.splittable = e - b > 1 && longest > 0;
    return box;
}

}  // namespace

std::vector<Point> median_cut_centres(const WeightedPoints& pts, int n) {
    if (pts.size() == 0 || n <= 0) return {};
    std::vector<std::uint32_t> idx(pts.size());
    std::iota(idx.begin(), idx.end(), 0u);
    std::vector<Box> boxes{make_box(pts, idx, 0, idx.size())};
    while (int(boxes.size()) < n) {
        // The splittable box of largest variance (first one on ties: deterministic).
        int best = -1;
        for (int i = 0; i < int(boxes.size()); ++i) {
            if (boxes[i].splittable && (best < 0 || boxes[i].sse > boxes[best].sse)) best = i;
        }
        if (best < 0) break;
        const Box box = boxes[best];
        const int axis = box.axis;
        auto first = idx.begin() + std::ptrdiff_t(box.begin);
        auto last = idx.begin() + std::ptrdiff_t(box.end);
        std::sort(first, last, [&](std::uint32_t a, std::uint32_t b) {
            const float pa = pts.points[a][axis], pb = pts.points[b][axis];
            return pa < pb || (pa == pb && a < b);
        });
        // Weighted median: the first position where the running weight reaches half; both
        // halves keep at least one point and equal coordinates stay on one side when possible.
        double acc = 0;
        std::size_t cut = box.begin + 1;
        for (std::size_t i = box.begin; i < box.end - 1; ++i) {
            acc += pts.weights[idx[i]];
            cut = i + 1;
            if (acc >= box.weight / 2) break;
        }
        const float v = pts.points[idx[cut - 1]][axis];
        std::size_t up = cut;
        while (up < box.end && pts.points[idx[up]][axis] == v) ++up;
        if (up < box.end) {
            cut = up;
        } else {
            std::size_t down = cut;
            while (down > box.begin + 1 && pts.points[idx[down - 1]][axis] == v) --down;
            if (down > box.begin) cut = down;
        }
        boxes[best] = make_box(pts, idx, box.begin, cut);
        boxes.push_back(make_box(pts, idx, cut, box.end));
    }
    std::vector<Point> centres;
    centres.reserve(boxes.size());
    for (const Box& b : boxes) centres.push_back(b.mean);
    return centres;
}

}  // namespace imgtool::quantize
