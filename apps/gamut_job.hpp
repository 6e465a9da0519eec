// The work of `imgtool gamut`, callable from other commands (the demo): gamut areas, the share of
// an image's pixels outside each gamut, and the chromaticity diagram written to `output`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "color/core/error.hpp"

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

}  // namespace imgtool::cli
