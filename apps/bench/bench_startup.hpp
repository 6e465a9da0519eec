// `imgtool bench startup`: whole-process wall time of one-shot commands, the way users call
// imgtool in shell loops, against the programs they would call instead (djpeg, ImageMagick's
// convert) in the same run. Each command is started with fork/exec, its output sent to
// /dev/null, and timed from fork to exit with a monotonic clock: 2 warm-ups, then the median
// (and minimum) of the timed runs.
#pragma once

#include <string>
#include <vector>

#include "apps/bench/bench_process.hpp"
#include "apps/bench/harness.hpp"

namespace imgtool::bench {

struct StartupBenchOptions {
    std::string image = "data/images/kodim01.png";  // the photograph the commands work on
    int runs = 11;
};

// Rows: `imgtool --version`; `imgtool decode photo.jpg out.ppm` vs `djpeg`; `imgtool convert`
// of a 3072×2048 PNG (the photo tiled 4×4) to PPM vs ImageMagick `convert`; a TIFF → PPM
// convert (the OpenImageIO module's load) vs `oiiotool`. Ratio = our time / the reference's
// (lower is better here).
Result<Report> run_startup_bench(const StartupBenchOptions& options);

// The reference programs of the start-up bench (a row whose reference is missing from $PATH,
// see program_on_path, is measured without it).
std::vector<std::string> startup_reference_programs();

}  // namespace imgtool::bench
