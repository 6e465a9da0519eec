// `imgtool bench quantize`: per image, colour count, dithering and method, the PSNR and mean
// ΔE00 of the quantized image and the time of palette + mapping (median of >= 5 runs,
// in-process), side by side with libimagequant at speeds 1, 4 (its default) and 10 in the same
// run; the ratio column is our time over libimagequant's at speed 4. "mean" rows average PSNR
// and ΔE00 over the images and add up the times; "target" rows check the goal: the best
// project method without dithering reaches libimagequant's (speed 4) mean PSNR in no more time.
#pragma once

#include <string>
#include <vector>

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

struct QuantizeBenchOptions {
    std::vector<std::string> inputs;
    std::vector<int> colors = {256, 64, 16};
    std::vector<std::string> methods = {"kmeans", "median-cut", "octree", "popularity"};
    std::vector<std::string> dithers = {"none", "fs"};
    std::vector<int> liq_speeds = {1, 4, 10};
    int threads = 1;
    TimingOptions timing{1, 5, 0};
};

Result<Report> run_quantize_bench(const QuantizeBenchOptions& options);

}  // namespace imgtool::bench
