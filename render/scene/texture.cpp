// Texture lookups and image-texture construction (see texture.hpp; OpenGL 2.1 §3.8.7–3.8.9).
#include "render/scene/texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <utility>

#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/transfer.hpp"
#include "render/scene/mipmap.hpp"

namespace imgtool::render {

namespace {

constexpr Vec4 kNoImage{0, 0, 0, 1};

// Texel coordinates beyond ±2^40 carry no fraction worth filtering and would overflow the
// integer index arithmetic below; clamping them keeps every index exact in long long.
constexpr double kMaxTexelCoordinate = 1099511627776.0;

Vec4 texel(const TextureLevel& level, int i, int j) {
    const float* p =
        &level.rgba[4 * (std::size_t(j) * std::size_t(level.width) + std::size_t(i))];
    return {p[0], p[1], p[2], p[3]};
}

Vec4 weighted(const Vec4& a, double wa, const Vec4& b, double wb) {
    return {wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z, wa * a.w + wb * b.w};
}

// Parity of the cell index ⌊c⌋, without converting to an integer (far hits at grazing angles
// give cell indices beyond any integer type): fmod of the floored value by 2 is exact.
// NaN counts as even.
bool odd_cell(double c) {
    const double f = std::floor(c);
    return std::isfinite(f) && std::fmod(f, 2.0) != 0.0;
}

}  // namespace

// ---- wrap and texel selection ----

int wrap_texel(long long i, int size, TextureWrap wrap) {
    const long long n = size;
    switch (wrap) {
        case TextureWrap::clamp_to_edge:
            return int(std::clamp<long long>(i, 0, n - 1));
        case TextureWrap::mirrored_repeat: {
            // §3.8.7: mirror(f) = frac(f) when ⌊f⌋ is even, 1 − frac(f) when odd, then clamped
            // to the edge texels. On texel indices: period 2n, the second half reversed.
            long long m = i % (2 * n);
            if (m < 0) m += 2 * n;
            return int(m < n ? m : 2 * n - 1 - m);
        }
        case TextureWrap::repeat:
            break;
    }
    // REPEAT ignores the integer part of the coordinate: i mod n, non-negative.
    long long m = i % n;
    return int(m < 0 ? m + n : m);
}

Vec4 sample_level(const TextureLevel& level, double s, double t, bool linear, TextureWrap wrap_s,
                  TextureWrap wrap_t) {
    if (level.width <= 0 || level.height <= 0) return kNoImage;
    double u = s * level.width, v = t * level.height;
    if (!std::isfinite(u) || !std::isfinite(v)) return texel(level, 0, 0);
    u = std::clamp(u, -kMaxTexelCoordinate, kMaxTexelCoordinate);
    v = std::clamp(v, -kMaxTexelCoordinate, kMaxTexelCoordinate);
    if (!linear) {
        // NEAREST: the texel whose square contains (u, v), i = ⌊u⌋, j = ⌊v⌋.
        return texel(level, wrap_texel((long long)std::floor(u), level.width, wrap_s),
                     wrap_texel((long long)std::floor(v), level.height, wrap_t));
    }
    // LINEAR: the 2 × 2 texels around (u, v), centres at integer + ½.
    const double fu = std::floor(u - 0.5), fv = std::floor(v - 0.5);
    const double alpha = (u - 0.5) - fu, beta = (v - 0.5) - fv;
    const long long i0 = (long long)fu, j0 = (long long)fv;
    const int i0w = wrap_texel(i0, level.width, wrap_s);
    const int i1w = wrap_texel(i0 + 1, level.width, wrap_s);
    const int j0w = wrap_texel(j0, level.height, wrap_t);
    const int j1w = wrap_texel(j0 + 1, level.height, wrap_t);
    const Vec4 bottom = weighted(texel(level, i0w, j0w), 1 - alpha, texel(level, i1w, j0w), alpha);
    const Vec4 top = weighted(texel(level, i0w, j1w), 1 - alpha, texel(level, i1w, j1w), alpha);
    return weighted(bottom, 1 - beta, top, beta);
}

// ---- level of detail and level choice ----

double texture_lod(double dsdx, double dtdx, double dsdy, double dtdy, int width, int height) {
    // u = s·w_t, v = t·h_t, so ∂u/∂x = w·∂s/∂x etc.
    const double rho_x = std::hypot(dsdx * width, dtdx * height);
    const double rho_y = std::hypot(dsdy * width, dtdy * height);
    return std::log2(std::max(rho_x, rho_y));
}

double magnification_threshold(const SamplerState& sampler) {
    const bool nearest_mipmap = sampler.min_filter == MinFilter::nearest_mipmap_nearest ||
                                sampler.min_filter == MinFilter::nearest_mipmap_linear;
    return sampler.mag_filter == MagFilter::linear && nearest_mipmap ? 0.5 : 0.0;
}

MipChoice choose_mip_levels(double lambda, const SamplerState& sampler, int level_count) {
    MipChoice c;
    // NaN lands here too (its comparison is false): the cheapest defined answer.
    if (!(lambda > magnification_threshold(sampler))) {
        c.magnified = true;
        c.linear = sampler.mag_filter == MagFilter::linear;
        return c;
    }
    const int q = std::max(level_count, 1) - 1;
    switch (sampler.min_filter) {
        case MinFilter::nearest:
        case MinFilter::linear:
            c.linear = sampler.min_filter == MinFilter::linear;
            return c;
        case MinFilter::nearest_mipmap_nearest:
        case MinFilter::linear_mipmap_nearest:
            c.linear = sampler.min_filter == MinFilter::linear_mipmap_nearest;
            if (lambda <= 0.5) c.level1 = 0;
            else if (lambda <= q + 0.5) c.level1 = int(std::ceil(lambda + 0.5)) - 1;
            else c.level1 = q;
            c.level2 = c.level1;
            return c;
        case MinFilter::nearest_mipmap_linear:
        case MinFilter::linear_mipmap_linear:
            c.linear = sampler.min_filter == MinFilter::linear_mipmap_linear;
            if (lambda < q) {
                const double d1 = std::floor(lambda);
                c.level1 = int(d1);
                c.level2 = c.level1 + 1;
                c.blend = lambda - d1;
            } else {
                c.level1 = c.level2 = q;
            }
            return c;
    }
    return c;
}

Vec4 sample_rgba(const Texture& t, double s, double t_coord, double lambda,
                 const SamplerState& sampler) {
    if (!t.levels || t.levels->empty()) return kNoImage;
    const std::vector<TextureLevel>& levels = *t.levels;
    const MipChoice c = choose_mip_levels(lambda, sampler, int(levels.size()));
    const Vec4 a = sample_level(levels[std::size_t(c.level1)], s, t_coord, c.linear,
                                sampler.wrap_s, sampler.wrap_t);
    if (c.level2 == c.level1 || c.blend == 0) return a;
    const Vec4 b = sample_level(levels[std::size_t(c.level2)], s, t_coord, c.linear,
                                sampler.wrap_s, sampler.wrap_t);
    return weighted(a, 1 - c.blend, b, c.blend);
}

// ---- the renderers' lookups ----

Vec4 sample_image_rgba(const Texture& t, double u, double v) {
    // The ray tracer has no ray differentials to estimate a footprint from, so it asks for
    // λ = 0: magnification, level 0 with the scene filter's NEAREST or LINEAR (texture.hpp).
    return sample_rgba(t, u, v, 0.0, t.sampler);
}

Vec3 sample_image(const Texture& t, double u, double v) { return rgb(sample_image_rgba(t, u, v)); }

Vec4 sample_texture_rgba(const Texture& t, const Vec3& p, double u, double v) {
    if (t.kind == TextureKind::image) return sample_image_rgba(t, u * t.uv_scale, v * t.uv_scale);
    // Checkerboard: parity of the cell indices ⌊x/s⌋ + ⌊y/s⌋ + ⌊z/s⌋. The tiny bias keeps
    // points exactly on a cell face (a plane through y = 0) from flickering between cells.
    const double s = t.scale;
    bool odd;
    if (t.use_uv) {
        odd = odd_cell(u / s) != odd_cell(v / s);
    } else {
        const double eps = 1e-9 * s;
        odd = (odd_cell((p.x + eps) / s) != odd_cell((p.y + eps) / s)) !=
              odd_cell((p.z + eps) / s);
    }
    const Vec3& c = odd ? t.color_b : t.color_a;
    return {c.x, c.y, c.z, 1};
}

Vec3 sample_texture(const Texture& t, const Vec3& p, double u, double v) {
    return rgb(sample_texture_rgba(t, p, u, v));
}

// ---- construction ----

Result<Texture> texture_from_texels(int width, int height, std::vector<float> rgba) {
    if (width < 1 || height < 1)
        return make_error(ErrorKind::invalid_argument,
                          "texture: size " + std::to_string(width) + "x" +
                              std::to_string(height) + " has no texels");
    // ints below 2^31: the product stays below 2^64
    if (rgba.size() != 4 * std::size_t(width) * std::size_t(height))
        return make_error(ErrorKind::size_mismatch,
                          "texture: " + std::to_string(rgba.size()) + " floats for a " +
                              std::to_string(width) + "x" + std::to_string(height) +
                              " RGBA texture");
    TextureLevel base;
    base.width = width;
    base.height = height;
    base.rgba = std::move(rgba);
    Texture t;
    t.kind = TextureKind::image;
    t.width = width;
    t.height = height;
    t.levels = std::make_shared<const std::vector<TextureLevel>>(build_mip_pyramid(std::move(base)));
    return t;
}

Result<Texture> texture_from_image(ConstImageView image) {
    if (image.empty())
        return make_error(ErrorKind::invalid_argument, "texture: the image is empty");
    const bool encoded = image.type() != SampleType::float32;
    auto rgba = convert(image, SampleType::float32, 4);
    if (!rgba) return rgba.error();
    const int w = rgba->width(), h = rgba->height();
    std::vector<float> texels(std::size_t(w) * std::size_t(h) * 4);
    for (int y = 0; y < h; ++y) {
        const float* row = rgba->row_as<float>(y);
        // File row y (top first) is texel row j = h − 1 − y (bottom first, t up).
        float* out = &texels[std::size_t(h - 1 - y) * std::size_t(w) * 4];
        for (int i = 0; i < w * 4; ++i) {
            const bool colour = i % 4 != 3;  // alpha is not sRGB-encoded
            out[i] = encoded && colour ? float(color::srgb_decode_clamped(row[i])) : row[i];
        }
    }
    return texture_from_texels(w, h, std::move(texels));
}

Status load_image_texture(const std::string& path, Texture& t) {
    auto img = read_image(path);
    if (!img) return img.error();
    auto made = texture_from_image(img->view());
    if (!made) {
        Error e = made.error();
        if (e.path.empty()) e.path = path;
        return e;
    }
    t.kind = TextureKind::image;
    t.width = made->width;
    t.height = made->height;
    t.levels = std::move(made->levels);
    return {};
}

}  // namespace imgtool::render
