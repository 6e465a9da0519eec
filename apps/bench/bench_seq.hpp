// `imgtool bench seq`: frame-sequence coding in its three modes (lossless, open- and closed-loop
// lossy) on a frame set: bits per pixel, encode/decode megapixels per second (median of ≥ 5),
// and the per-frame maximum error that shows open-loop drift against the closed-loop Q/2 bound.
#pragma once

#include <string>
#include <vector>

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

struct SeqBenchOptions {
    std::vector<std::string> inputs;
    int step = 8;
    int keyframe_interval = 16;
    TimingOptions timing;
};

Result<Report> run_seq_bench(const SeqBenchOptions& options);

}  // namespace imgtool::bench
