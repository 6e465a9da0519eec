// Texture lookups (see texture.hpp).
#include "render/scene/texture.hpp"

#include <cmath>

#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/transfer.hpp"

namespace imgtool::render {

namespace {

int wrap_index(long long i, int n, TextureWrap w) {
    if (w == TextureWrap::clamp) return int(std::clamp<long long>(i, 0, n - 1));
    long long m = i % n;
    return int(m < 0 ? m + n : m);
}

Vec3 texel(const Texture& t, int x, int y) {
    const float* p = t.pixels->data() + 3 * (std::size_t(y) * t.width + x);
    return {p[0], p[1], p[2]};
}

}  // namespace

Vec3 sample_image(const Texture& t, double u, double v) {
    if (!t.pixels || t.width == 0) return Vec3{0};
    // Texel centres at (i + 0.5)/width; row 0 is the top (v = 1).
    double x = u * t.width - 0.5;
    double y = (1 - v) * t.height - 0.5;
    if (!std::isfinite(x) || !std::isfinite(y)) return texel(t, 0, 0);
    x = std::clamp(x, -1e9, 1e9);
    y = std::clamp(y, -1e9, 1e9);
    if (t.filter == TextureFilter::nearest) {
        return texel(t, wrap_index(std::llround(x), t.width, t.wrap),
                     wrap_index(std::llround(y), t.height, t.wrap));
    }
    double fx = std::floor(x), fy = std::floor(y);
    double ax = x - fx, ay = y - fy;
    int x0 = wrap_index((long long)fx, t.width, t.wrap), x1 = wrap_index((long long)fx + 1, t.width, t.wrap);
    int y0 = wrap_index((long long)fy, t.height, t.wrap), y1 = wrap_index((long long)fy + 1, t.height, t.wrap);
    Vec3 top = lerp(texel(t, x0, y0), texel(t, x1, y0), ax);
    Vec3 bot = lerp(texel(t, x0, y1), texel(t, x1, y1), ax);
    return lerp(top, bot, ay);
}

// Parity of the cell index ⌊c⌋, without converting to an integer (far hits at grazing angles
// give cell indices beyond any integer type): fmod of the floored value by 2 is exact.
// NaN counts as even.
static bool odd_cell(double c) {
    const double f = std::floor(c);
    return std::isfinite(f) && std::fmod(f, 2.0) != 0.0;
}

Vec3 sample_texture(const Texture& t, const Vec3& p, double u, double v) {
    if (t.kind == TextureKind::image) return sample_image(t, u * t.uv_scale, v * t.uv_scale);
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
    return odd ? t.color_b : t.color_a;
}

Status load_image_texture(const std::string& path, Texture& t) {
    auto img = read_image(path);
    if (!img) return img.error();
    const bool encoded = img->type() != SampleType::float32;
    auto rgb = convert(img->view(), SampleType::float32, 3);
    if (!rgb) return rgb.error();
    auto px = std::make_shared<std::vector<float>>(std::size_t(rgb->width()) * rgb->height() * 3);
    for (int y = 0; y < rgb->height(); ++y) {
        const float* row = rgb->row_as<float>(y);
        for (int i = 0; i < rgb->width() * 3; ++i) {
            (*px)[std::size_t(y) * rgb->width() * 3 + i] =
                encoded ? float(color::srgb_decode_clamped(row[i])) : row[i];
        }
    }
    t.kind = TextureKind::image;
    t.width = rgb->width();
    t.height = rgb->height();
    t.pixels = std::move(px);
    return {};
}

}  // namespace imgtool::render
