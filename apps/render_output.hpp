// Output of `imgtool render`: the statistics as JSON, and an OpenEXR writer for the colour plus
// the AOV channels (depth Z, normal N.x/N.y/N.z, albedo albedo.R/G/B) as a LayeredImage
// (color/core/image_io.hpp: any number of named channels, written atomically and verified).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "color/core/error.hpp"
#include "render/raster/scene_renderer.hpp"
#include "render/ray/tracer.hpp"

namespace imgtool::cli {

struct AovSelection {
    bool depth = false, normal = false, albedo = false;
    bool any() const { return depth || normal || albedo; }
};

nlohmann::json render_stats_json(const render::RenderResult& r);
// The rasterizer's statistics as JSON (what it did and what it skipped).
nlohmann::json raster_stats_json(const render::raster::SceneRasterResult& r);

// The frame range of a --frames A:B option: two whole numbers with 0 <= A <= B (the rule of
// `imgtool render --frames`); invalid-argument saying what is expected otherwise. Whether B is
// a frame of the scene is the caller's check.
Result<std::pair<int, int>> parse_frame_span(const std::string& text);

// Half-float RGB (linear) plus the selected AOVs in float, ZIP-compressed.
Status write_exr_with_aovs(const std::string& path, const render::RenderResult& r,
                           const AovSelection& aovs);

}  // namespace imgtool::cli
