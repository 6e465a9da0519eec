// The work of `imgtool gamut`, callable from other commands (the demo): gamut areas, the share of
// an image's pixels outside each gamut, and the chromaticity diagram written to `output`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::cli {

struct GamutJob {
    std::vector<std::string> spaces{"srgb", "p3", "rec2020", "cie-rgb"};  // or "printer"
    std::string image, image_space;  // optional image and the RGB space of its samples
    std::string output;              // diagram to write; empty: none
    int size = 900;
    std::size_t max_points = 200000;  // scatter subsample
};

// {"spaces": [{name, area_xy, area_uv[, outside_pixels, outside_percent]}], "image", "pixels",
//  "image_space", "output"}.
Result<nlohmann::json> gamut_job(const GamutJob& job);

// The same for pixels already in memory (the Python module's gamut_diagram): `image` (RGB or
// RGBA in job.image_space, else its tag's RGB space, else sRGB; nullptr: none, job.image is
// then only the name in the summary) and, when `draw`, the diagram as an image instead of a file.
struct GamutResult {
    nlohmann::json summary;
    Image diagram;  // uint8 RGB, job.size pixels square; empty unless drawn
};
Result<GamutResult> gamut_analysis(const GamutJob& job, const ConstImageView* image, bool draw);

}  // namespace imgtool::cli
