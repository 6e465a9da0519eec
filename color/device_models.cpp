#include "color/device_models.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace imgtool::color {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool any_nan(const Vec3& v) { return std::isnan(v[0]) || std::isnan(v[1]) || std::isnan(v[2]); }
Vec3 clamp01(const Vec3& v) {
    return {std::clamp(v[0], 0.0, 1.0), std::clamp(v[1], 0.0, 1.0), std::clamp(v[2], 0.0, 1.0)};
}

// Hue in degrees of a clamped RGB with max > min (Foley/van Dam, 13.3.4).
double hue_of(const Vec3& c, double mx, double delta) {
    double h;
    if (mx == c[0]) h = (c[1] - c[2]) / delta;        // between yellow and magenta
    else if (mx == c[1]) h = 2 + (c[2] - c[0]) / delta;  // between cyan and yellow
    else h = 4 + (c[0] - c[1]) / delta;               // between magenta and cyan
    h *= 60;
    if (h < 0) h += 360;
    return h >= 360 ? h - 360 : h;
}

// RGB of a hue (degrees, any value: reduced mod 360) with chroma c and offset m (Smith 1978).
Vec3 from_hue(double h, double c, double m) {
    h = std::fmod(h, 360.0);
    if (h < 0) h += 360;
    const double hp = h / 60;
    const double x = c * (1 - std::fabs(std::fmod(hp, 2.0) - 1));
    Vec3 r;
    if (hp < 1) r = {c, x, 0};
    else if (hp < 2) r = {x, c, 0};
    else if (hp < 3) r = {0, c, x};
    else if (hp < 4) r = {0, x, c};
    else if (hp < 5) r = {x, 0, c};
    else r = {c, 0, x};
    return {r[0] + m, r[1] + m, r[2] + m};
}

std::uint8_t round_level(std::uint8_t v, unsigned levels) {  // v·levels/255, half up
    return std::uint8_t((unsigned(v) * levels * 2 + 255) / 510);
}

}  // namespace

Vec3 rgb_to_cmy(const Vec3& rgb) { return {1 - rgb[0], 1 - rgb[1], 1 - rgb[2]}; }
Vec3 cmy_to_rgb(const Vec3& cmy) { return {1 - cmy[0], 1 - cmy[1], 1 - cmy[2]}; }

std::array<double, 4> rgb_to_cmyk(const Vec3& rgb, double removal) {
    const Vec3 c = rgb_to_cmy(rgb);
    const double k = removal * std::min({c[0], c[1], c[2]});
    return {c[0] - k, c[1] - k, c[2] - k, k};
}

Vec3 cmyk_to_rgb(const std::array<double, 4>& cmyk) {
    return cmy_to_rgb({cmyk[0] + cmyk[3], cmyk[1] + cmyk[3], cmyk[2] + cmyk[3]});
}

Vec3 rgb_to_hls(const Vec3& rgb) {
    if (any_nan(rgb)) return {kNaN, kNaN, kNaN};
    const Vec3 c = clamp01(rgb);
    const double mx = std::max({c[0], c[1], c[2]}), mn = std::min({c[0], c[1], c[2]});
    const double l = (mx + mn) / 2, delta = mx - mn;
    if (delta == 0) return {0, l, 0};
    const double s = l <= 0.5 ? delta / (mx + mn) : delta / (2 - mx - mn);
    return {hue_of(c, mx, delta), l, s};
}

Vec3 hls_to_rgb(const Vec3& hls) {
    if (any_nan(hls)) return {kNaN, kNaN, kNaN};
    const double l = std::clamp(hls[1], 0.0, 1.0), s = std::clamp(hls[2], 0.0, 1.0);
    const double chroma = (1 - std::fabs(2 * l - 1)) * s;
    return from_hue(hls[0], chroma, l - chroma / 2);
}

Vec3 rgb_to_hsv(const Vec3& rgb) {
    if (any_nan(rgb)) return {kNaN, kNaN, kNaN};
    const Vec3 c = clamp01(rgb);
    const double mx = std::max({c[0], c[1], c[2]}), mn = std::min({c[0], c[1], c[2]});
    const double delta = mx - mn;
    if (delta == 0) return {0, 0, mx};
    return {hue_of(c, mx, delta), delta / mx, mx};
}

Vec3 hsv_to_rgb(const Vec3& hsv) {
    if (any_nan(hsv)) return {kNaN, kNaN, kNaN};
    const double s = std::clamp(hsv[1], 0.0, 1.0), v = std::clamp(hsv[2], 0.0, 1.0);
    const double chroma = v * s;
    return from_hue(hsv[0], chroma, v - chroma);
}

Vec3 rgb_to_ycbcr(const Vec3& rgb, YCbCrCoefficients k) {
    const double y = k.kr * rgb[0] + (1 - k.kr - k.kb) * rgb[1] + k.kb * rgb[2];
    return {y, (rgb[2] - y) / (2 * (1 - k.kb)), (rgb[0] - y) / (2 * (1 - k.kr))};
}

Vec3 ycbcr_to_rgb(const Vec3& ycc, YCbCrCoefficients k) {
    const double r = ycc[0] + 2 * (1 - k.kr) * ycc[2];
    const double b = ycc[0] + 2 * (1 - k.kb) * ycc[1];
    const double g = (ycc[0] - k.kr * r - k.kb * b) / (1 - k.kr - k.kb);
    return {r, g, b};
}

std::uint16_t pack_rgb565(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    return std::uint16_t(round_level(r, 31) << 11 | round_level(g, 63) << 5 | round_level(b, 31));
}

std::array<std::uint8_t, 3> unpack_rgb565(std::uint16_t v) {
    const unsigned r = v >> 11 & 31, g = v >> 5 & 63, b = v & 31;
    return {std::uint8_t(r << 3 | r >> 2), std::uint8_t(g << 2 | g >> 4),
            std::uint8_t(b << 3 | b >> 2)};
}

std::uint16_t pack_rgb555(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    return std::uint16_t(round_level(r, 31) << 10 | round_level(g, 31) << 5 | round_level(b, 31));
}

std::array<std::uint8_t, 3> unpack_rgb555(std::uint16_t v) {
    const unsigned r = v >> 10 & 31, g = v >> 5 & 31, b = v & 31;
    return {std::uint8_t(r << 3 | r >> 2), std::uint8_t(g << 3 | g >> 2),
            std::uint8_t(b << 3 | b >> 2)};
}

std::uint32_t pack_rgba8888(std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a) {
    return std::uint32_t(r) << 24 | std::uint32_t(g) << 16 | std::uint32_t(b) << 8 | a;
}

std::array<std::uint8_t, 4> unpack_rgba8888(std::uint32_t v) {
    return {std::uint8_t(v >> 24), std::uint8_t(v >> 16), std::uint8_t(v >> 8), std::uint8_t(v)};
}

std::array<std::uint8_t, 4> premultiply(const std::array<std::uint8_t, 4>& c) {
    const unsigned a = c[3];
    auto m = [a](unsigned v) { return std::uint8_t((v * a * 2 + 255) / 510); };
    return {m(c[0]), m(c[1]), m(c[2]), c[3]};
}

std::array<std::uint8_t, 4> unpremultiply(const std::array<std::uint8_t, 4>& c) {
    const unsigned a = c[3];
    if (a == 0) return {0, 0, 0, 0};
    auto u = [a](unsigned v) { return std::uint8_t(std::min(255u, (v * 255 * 2 + a) / (2 * a))); };
    return {u(c[0]), u(c[1]), u(c[2]), c[3]};
}

}  // namespace imgtool::color
