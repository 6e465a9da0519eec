// Rate-distortion curves of the lossy bench: the Bjøntegaard delta rate (VCEG-M33, 2001) between
// two curves of (bits per pixel, PSNR) points, and an SVG plot of bpp against PSNR with one
// polyline per codec (apps/svg_plot.hpp, the plotting code of every report).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace imgtool::bench {

struct RdPoint {
    double bpp = 0, psnr_db = 0;
};

struct RdCurve {
    std::string name;
    std::vector<RdPoint> points;
};

// Average bitrate difference of `test` against `reference` at equal PSNR, in percent (negative
// = test is smaller): log(rate) fitted as a cubic in PSNR for each curve by least squares, both
// integrated over the overlap of their PSNR ranges, exp(mean difference) - 1. nullopt with
// fewer than 4 points per curve or no overlap.
std::optional<double> bd_rate_percent(const std::vector<RdPoint>& reference,
                                      const std::vector<RdPoint>& test);

// A self-contained SVG document (cli::plot_svg: axes from 0 bpp with nice ticks, one coloured
// polyline with markers and a legend entry per curve).
std::string rd_plot_svg(const std::vector<RdCurve>& curves, const std::string& title);

}  // namespace imgtool::bench
