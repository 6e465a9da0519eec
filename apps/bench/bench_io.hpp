// `imgtool bench io`: read and write throughput (megapixels/s) per file format through
// OpenImageIO, with libpng's simplified API as the in-process reference for 8-bit PNG.
#pragma once

#include <string>
#include <vector>

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

struct IoBenchOptions {
    std::vector<std::string> inputs;
    std::vector<std::string> formats = {"png", "jpeg", "tiff", "exr", "ppm", "bmp", "hdr"};
    TimingOptions timing;
    std::string scratch_dir;  // where the timed files go; empty: a fresh folder in $TMPDIR
};

Result<Report> run_io_bench(const IoBenchOptions& options);

}  // namespace imgtool::bench
