// Texture lookup for kd: a procedural checkerboard (solid, in world space, or on the surface
// parameters u, v) and image textures with nearest or bilinear filtering and repeat or clamp
// addressing. The rasterizer will extend this module (mipmaps) later.
#pragma once

#include "color/core/error.hpp"
#include "render/scene/scene.hpp"

namespace imgtool::render {

// The texture's colour at a surface point with parameters (u, v).
Vec3 sample_texture(const Texture& t, const Vec3& point, double u, double v);

// Image lookup alone (u, v in texture space: u right, v up; one period is [0, 1)).
Vec3 sample_image(const Texture& t, double u, double v);

// Loads an image file (through color/image_io, i.e. OpenImageIO) as linear RGB floats; 8- and
// 16-bit files are taken as sRGB-encoded and decoded with the IEC 61966-2-1 curve
// (color::srgb_decode_clamped of color/transfer.hpp).
Status load_image_texture(const std::string& path, Texture& t);

}  // namespace imgtool::render
