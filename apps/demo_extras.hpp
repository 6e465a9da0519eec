// The second part of `imgtool demo`: what the later issues added, run on the same shipped data —
// imgtool's own JPEG (quality 75, 4:2:0) and 256-colour k-means quantization per image (bytes,
// PSNR, mean CIEDE2000), a chromaticity diagram of the first image with the share of pixels
// outside each gamut, and the Whitted scene ray traced (DATA/scenes/whitted.json, when present).
// Outputs go to OUT/extras.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "color/core/error.hpp"

namespace imgtool::cli {

Result<nlohmann::json> run_demo_extras(const std::vector<std::string>& images,
                                       const std::string& data_dir, const std::string& out_dir,
                                       bool print_table);

}  // namespace imgtool::cli
