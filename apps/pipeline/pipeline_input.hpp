// The input of `imgtool pipeline`: the 8-bit sRGB image every codec codes, from an image file
// or from a scene rendered once.
//   - An image file is read through the CLI's format registry (apps/image_formats.hpp: PNG,
//     JPEG, .itc, EXR, ... on color/core/image_io.hpp) and brought to 8-bit sRGB by the colour
//     module from its own tag (color/image_difference.hpp image_in_space "srgb8"; an untagged
//     image is taken as sRGB; an 8-bit sRGB file is used as stored). Grey becomes RGB (Y
//     replicated, quantize/palette.hpp to_rgb8): the codecs and ΔE00 work on RGB(A).
//   - A scene (.json, render/scene/SCENE.md) is rendered at frame 0 by the ray tracer
//     (render/ray/tracer.hpp, centre sampling, 1 spp) or the rasterizer
//     (render/raster/scene_renderer.hpp, Gouraud, course lighting, no MSAA) — the defaults of
//     `imgtool render` — and converted as `imgtool render` writes PNG: render::to_srgb8
//     (IEC 61966-2-1 curve, color::srgb_encode_clamped, rounded). The linear float render is
//     kept for the EXR written beside the coded files.
#pragma once

#include <string>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::pipeline {

struct InputOptions {
    std::string path;
    std::string renderer = "ray";  // scenes: "ray" or "raster"
    int width = 0, height = 0;     // scenes: 0 = the camera's
    int threads = 0;               // scenes: render threads (0 = all cores)
};

struct PipelineInput {
    bool scene = false;
    Image reference;     // uint8 RGB or RGBA, tagged srgb: what every codec codes
    Image linear;        // scenes: the render, float RGB linear-srgb
    std::string source;  // the file as read ("768x512 rgb uint8 srgb") or "ray tracer"/"rasterizer"
    std::vector<std::string> notes;  // the rasterizer's notes (what it draws differently)
    double render_s = 0;
};

// The frames of `--frames A:B`: every frame rendered once, in order, from the scene loaded once
// (keyframes interpolated and simulations integrated per frame by render::scene_at_frame, as
// `imgtool render --frames` does), each converted to 8-bit sRGB like the single image above.
struct FramesInput {
    int first = 0, last = 0;    // scene frames A..B
    std::vector<Image> frames;  // uint8 RGB sRGB, frame A first
    std::string source;         // "ray tracer (...)" / "rasterizer (...)"
    std::vector<std::string> notes;
    double render_s = 0;  // all frames
};

// Renders frames first..last of the scene at options.path (frame progress on stderr when it is
// a terminal); invalid-argument when the range goes past the scene's last frame.
Result<FramesInput> render_frames(const InputOptions& options, int first, int last);

// True for a scene file (.json).
bool is_scene_path(const std::string& path);

// Reads or renders the input (ray tracer tile progress on stderr when it is a terminal).
Result<PipelineInput> prepare_input(const InputOptions& options);

}  // namespace imgtool::pipeline
