// The SVG plots of `bench all` (apps/svg_plot.hpp), each drawn from the records of one area:
//   rd.svg        codec-lossy: bits per pixel vs PSNR (RGB) per JPEG coder — imgtool (standard
//                 tables, optimized tables, trellis) and libjpeg-turbo (TurboJPEG, libjpeg
//                 -optimize) — mean over the images per quality, the first subsampling measured
//   aa.svg        render: ray tracer anti-aliasing, render ms vs RMSE against the high-sample
//                 reference render, one panel per scene with the jitter and adaptive curves
//                 (log-log)
//   quantize.svg  quantize: PSNR vs palette size per method and libimagequant speed, without
//                 dithering (else the first dither measured), mean over the images
//   sim.svg       sim: max position error of the mass on a spring vs step dt per integrator
//                 (log-log; the slope is the integrator's order)
//   lossless.svg  codec-lossless: bits per pixel vs encode MP/s and, in a second panel beside
//                 it, vs decode MP/s (log scale), one point per chain/preset and reference
//                 coder, one row of panels per kind of input (the "mean photo" and "mean
//                 synthetic" rows: mean bpp, all megapixels over all seconds)
// A plot whose area did not run (or gave no points) is left out.
#pragma once

#include <string>
#include <vector>

#include "apps/bench/bench_summary.hpp"

namespace imgtool::bench {

struct PlotFile {
    std::string name;  // "rd.svg"
    std::string svg;
};

std::vector<PlotFile> summary_plots(const std::vector<AreaResult>& areas);

// lossless.svg from the records of `imgtool bench codec --lossless` (also its --plot FILE): bits
// per pixel against encode MP/s (left) and decode MP/s (right, both log scale), one row of two
// panels per kind of input ("mean photo", "mean synthetic" rows), each with the series
// "imgtool chains and presets" and "reference coders", markers labelled by chain or reference
// (a preset and the chain it picked share one marker). A report without per-kind mean rows
// plots its "mean" rows, one without any mean rows its per-image rows.
std::string lossless_plot_svg(const Report& report);

// aa.svg from the records of `imgtool bench render` (also its --plot FILE): render time against
// RMSE, log-log, one panel per scene with a curve of the jitter sample counts and one of the
// adaptive sampler's thresholds (the single-point modes stay in the table).
std::string aa_plot_svg(const Report& report);

}  // namespace imgtool::bench
