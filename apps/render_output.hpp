// Output of `imgtool render`: the statistics as JSON, and an OpenEXR writer for the colour plus
// the AOV channels (depth Z, normal N.x/N.y/N.z, albedo albedo.R/G/B) as a LayeredImage
// (color/core/image_io.hpp: any number of named channels, written atomically and verified).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "color/core/error.hpp"
#include "render/ray/tracer.hpp"

namespace imgtool::cli {

struct AovSelection {
    bool depth = false, normal = false, albedo = false;
    bool any() const { return depth || normal || albedo; }
};

nlohmann::json render_stats_json(const render::RenderResult& r);

// Half-float RGB (linear) plus the selected AOVs in float, ZIP-compressed.
Status write_exr_with_aovs(const std::string& path, const render::RenderResult& r,
                           const AovSelection& aovs);

}  // namespace imgtool::cli
