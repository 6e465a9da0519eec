// Palette generation. Every method works on the weighted distinct colours of the image
// (quantize/histogram.hpp) in the chosen distance space and returns at most n cluster centres
// (points of that space); quantize/quantizer.hpp turns them into the 8-bit palette.
#pragma once

#include <cstdint>
#include <vector>

#include "quantize/color_space_map.hpp"
#include "quantize/histogram.hpp"

namespace imgtool::quantize {

// The distinct colours as points of the distance space, with their pixel counts as weights.
struct WeightedPoints {
    std::vector<Point> points;
    std::vector<float> weights;
    std::size_t size() const { return points.size(); }
};
WeightedPoints to_points(const ColorHistogram& h, const SpaceMap& space);
// The points merged per cell of a cube with `bits` bits per channel (of the 8-bit colours):
// one point per occupied cell at the weighted mean of its colours, with their total weight.
WeightedPoints reduce_points(const ColorHistogram& h, const WeightedPoints& pts, int bits);

// Popularity (Heckbert 1982, §3): the colours are binned into a 5-bit-per-channel cube (4 bits
// for alpha); the n most populated cells (ties by cell key) give the mean of their colours.
std::vector<Point> popularity_centres(const ColorHistogram& h, const WeightedPoints& pts, int n);

// Median cut (Heckbert 1982, §4): start with one box around all points; repeatedly take the
// box with the largest variance (weighted sum of squared deviations from its mean), split it
// along its longest axis at the weighted median; the centres are the boxes' weighted means.
std::vector<Point> median_cut_centres(const WeightedPoints& pts, int n);

// Octree (Gervautz & Purgathofer 1988): the colours are inserted into an 8-level tree keyed by
// successive bits of R, G, B (and A), each node keeping the sum of its colours; while there are
// more than n leaves, a reducible node of the deepest level (all children leaves; the one with
// the fewest pixels first) is merged into a leaf. The centres are the leaves' means.
std::vector<Point> octree_centres(const ColorHistogram& h, const WeightedPoints& pts, int n);

struct KMeansOptions {
    int max_iterations = 32;
    double tolerance = 1e-4;  // stop when the error drops by less than this fraction
    int threads = 1;
};
struct KMeansStats {
    int iterations = 0;
    double initial_sse = 0, final_sse = 0;  // weighted squared error of the points
};

// k-means (Lloyd 1982) on the weighted points from the initial centres (median cut): assign
// each point to its nearest centre, move each centre to the weighted mean of its points, until
// the error stops falling. Assignment uses Hamerly's (2010) bounds so points whose nearest
// centre cannot have changed are skipped; an emptied centre moves to the point of largest
// error. Deterministic: no random numbers, sums in point order, any thread count.
std::vector<Point> kmeans_centres(const WeightedPoints& pts, std::vector<Point> centres,
                                  const KMeansOptions& options, KMeansStats* stats = nullptr);

}  // namespace imgtool::quantize
