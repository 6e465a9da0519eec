// Textures of both renderers: a procedural checkerboard (solid, in world space, or on the
// surface parameters u, v) and RGBA image textures sampled as OpenGL 2.1 samples them: wrap
// modes REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT (§3.8.7), NEAREST and LINEAR texel selection
// (§3.8.8), the level of detail λ (§3.8.8, eq. 3.20), the magnification/minification switch
// (§3.8.9) and the four mip-map filters over the pyramid of render/scene/mipmap.hpp.
//
// Coordinates: s right, t up, one period of the image is [0, 1)²; t = 0 is the bottom of the
// image file (texel row j = 0, as glTexImage2D stores it), t = 1 its top. A scene texture's
// `uv_scale` ("scale" in the file) multiplies the surface's (u, v) in sample_texture*; callers of
// sample_rgba apply it themselves (to s, t and to their derivatives).
//
// The ray tracer has no ray differentials, so it samples level 0 only (sample_image*, λ = 0:
// magnification, i.e. the scene filter's own NEAREST or LINEAR on the full image); the
// rasterizer computes λ from screen-space derivatives (texture_lod) and calls sample_rgba.
#pragma once

#include <string>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"
#include "render/scene/scene.hpp"

namespace imgtool::render {

// An RGBA colour (linear, straight alpha).
struct Vec4 {
    double x = 0, y = 0, z = 0, w = 0;
};
inline Vec3 rgb(const Vec4& c) { return {c.x, c.y, c.z}; }

// ---- lookups of both renderers ----

// The texture's colour at a surface point with parameters (u, v); alpha is 1 for checkers.
Vec3 sample_texture(const Texture& t, const Vec3& point, double u, double v);
Vec4 sample_texture_rgba(const Texture& t, const Vec3& point, double u, double v);

// Image lookup on level 0 with the texture's own sampler (u, v as s, t above, before uv_scale).
// An image-less texture gives black (alpha 1).
Vec3 sample_image(const Texture& t, double u, double v);
Vec4 sample_image_rgba(const Texture& t, double u, double v);

// ---- OpenGL sampling (the rasterizer) ----

// λ = log2 ρ, ρ = max(√((∂u/∂x)² + (∂v/∂x)²), √((∂u/∂y)² + (∂v/∂y)²)) with u = s·width,
// v = t·height (GL 2.1 §3.8.8, eq. 3.20; width, height of level 0). −∞ when every derivative is 0.
double texture_lod(double dsdx, double dtdx, double dsdy, double dtdy, int width, int height);

// The switch point c of §3.8.9: λ ≤ c magnifies. c = 0.5 when the magnification filter is LINEAR
// and the minification filter is NEAREST_MIPMAP_NEAREST or NEAREST_MIPMAP_LINEAR, else 0.
double magnification_threshold(const SamplerState& sampler);

// Which levels a lookup at λ reads (§3.8.8, "Mipmapping", with level_base = 0 and q the last of
// `level_count` levels) and how it filters within them:
//   λ ≤ c (or NaN): level 0 with the magnification filter;
//   NEAREST, LINEAR: level 0;
//   *_MIPMAP_NEAREST: d = 0 for λ ≤ ½, ⌈λ + ½⌉ − 1 for ½ < λ ≤ q + ½, else q;
//   *_MIPMAP_LINEAR: d1 = ⌊λ⌋ and d2 = d1 + 1 for λ < q, else d1 = d2 = q; blended
//   (1 − frac λ)·τ1 + frac λ·τ2.
struct MipChoice {
    bool magnified = false;
    bool linear = false;  // LINEAR (bilinear) within a level, else NEAREST
    int level1 = 0, level2 = 0;
    double blend = 0;  // weight of level2
};
MipChoice choose_mip_levels(double lambda, const SamplerState& sampler, int level_count);

// Index i of a texel row or column of `size` texels after the wrap mode, in the integer form
// that the coordinate wraps of §3.8.7 amount to: REPEAT i mod size, CLAMP_TO_EDGE
// clamp(i, 0, size − 1), MIRRORED_REPEAT the period-2·size reflection (i and −1 − i read the same
// texel, as do size − 1 and size). Precondition: size ≥ 1.
int wrap_texel(long long i, int size, TextureWrap wrap);

// One level, NEAREST (i = ⌊u⌋, j = ⌊v⌋) or LINEAR (i0 = ⌊u − ½⌋, α = frac(u − ½), the same in v,
// texels i0, i0 + 1 and j0, j0 + 1 after the wrap; τ = (1−α)(1−β)τ00 + α(1−β)τ10 + (1−α)βτ01 +
// αβτ11), u = s·width, v = t·height (§3.8.8). Non-finite coordinates read texel (0, 0).
Vec4 sample_level(const TextureLevel& level, double s, double t, bool linear, TextureWrap wrap_s,
                  TextureWrap wrap_t);

// The full lookup at level of detail λ (texture_lod) under `sampler`. Reads only immutable data:
// safe from any number of threads. An image-less texture gives black (alpha 1).
Vec4 sample_rgba(const Texture& t, double s, double t_coord, double lambda,
                 const SamplerState& sampler);

// ---- making image textures (all build the pyramid, render/scene/mipmap.hpp) ----

// Loads an image file (through color/image_io, i.e. OpenImageIO) as linear RGBA floats; 8- and
// 16-bit files are taken as sRGB-encoded and their colour decoded with the IEC 61966-2-1 curve
// (color::srgb_decode_clamped of color/transfer.hpp), alpha as stored; float files as they are.
// Grey is replicated to RGB, alpha is 1 where the file has none. Sets kind, levels, width,
// height; keeps the sampler and uv_scale.
Status load_image_texture(const std::string& path, Texture& t);

// The same from an image in memory (rows top to bottom, as files and Image store them).
Result<Texture> texture_from_image(ConstImageView image);

// An image texture from linear RGBA floats in texel order: texel (i, j) at 4·(j·width + i), row
// j = 0 at t = 0 (the bottom). Errors unless width, height ≥ 1 and rgba.size() = 4·width·height.
Result<Texture> texture_from_texels(int width, int height, std::vector<float> rgba);

}  // namespace imgtool::render
