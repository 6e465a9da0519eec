// The SVG plots of `bench all` (apps/svg_plot.hpp), each drawn from the records of one area:
//   rd.svg        codec-lossy: bits per pixel vs PSNR (RGB) per JPEG coder — imgtool (standard
//                 tables, optimized tables, trellis) and libjpeg-turbo (TurboJPEG, libjpeg
//                 -optimize) — mean over the images per quality, the first subsampling measured
//   aa.svg        render: ray tracer anti-aliasing modes, render ms vs RMSE against the
//                 high-sample reference render, one series per scene (log-log)
//   quantize.svg  quantize: PSNR vs palette size per method and libimagequant speed, without
//                 dithering (else the first dither measured), mean over the images
//   sim.svg       sim: max position error of the mass on a spring vs step dt per integrator
//                 (log-log; the slope is the integrator's order)
//   lossless.svg  codec-lossless: bits per pixel vs encode MP/s per chain and reference coder
//                 (the "mean" rows: mean bpp, all megapixels over all seconds)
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

}  // namespace imgtool::bench
