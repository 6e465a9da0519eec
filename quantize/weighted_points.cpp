// The distinct colours of a histogram as weighted points of the distance space.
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
