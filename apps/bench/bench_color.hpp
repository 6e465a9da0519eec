// `imgtool bench color`: whole-image colour conversions of 8-bit sRGB images, imgtool's own
// (color/image_color.hpp, 1 and 2 threads) side by side with OpenColorIO's CPU processor (exact
// and default optimisation; single-threaded per call) and lcms2 (default flags and
// cmsFLAGS_NOOPTIMIZE), in the same run: megapixels per second, ratios, and each one's maximum
// absolute error against a double-precision reference.
#pragma once

#include <string>
#include <vector>

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

struct ColorBenchOptions {
    std::vector<std::string> inputs;
    std::string ocio_config;  // empty: $OCIO, else the shipped config
    TimingOptions timing;
};

Result<Report> run_color_bench(const ColorBenchOptions& options);

}  // namespace imgtool::bench
