// Distance spaces of the quantizer. Lab comes from color/lab.hpp (CIE 15:2004), the sRGB curve
// (IEC 61966-2-1) of linear RGB from color/transfer.hpp.
#include "quantize/color_space_map.hpp"

#include <algorithm>
#include <cmath>

#include "color/lab.hpp"
#include "color/transfer.hpp"

namespace imgtool::quantize {

namespace {

// Weights of the "weighted" space: d² = 2 ΔR² + 4 ΔG² + 3 ΔB², so the axes scale by √w.
constexpr float kWr = 1.41421356f, kWg = 2.0f, kWb = 1.73205081f;

std::uint8_t round_clamp(double v) {
    if (!(v > 0)) return 0;  // also NaN
    if (v >= 255) return 255;
    return std::uint8_t(v + 0.5);
}

std::uint8_t linear_to_srgb8(double linear) {
    return round_clamp(color::srgb_encode(std::clamp(linear, 0.0, 1.0)) * 255.0);
}

}  // namespace

SpaceMap::SpaceMap(Space space, bool alpha)
    : space_(space), alpha_(alpha), alpha_scale_(space == Space::lab ? 100.0f / 255.0f : 1.0f) {
    const float* table = color::srgb8_to_linear_table();
    for (int v = 0; v < 256; ++v) linear_[std::size_t(v)] = 255.0f * table[v];
}

Point SpaceMap::to_point(Rgba8 c) const {
    const float a = alpha_ ? float(c.a) * alpha_scale_ : 0.0f;
    switch (space_) {
        case Space::rgb: return {float(c.r), float(c.g), float(c.b), a};
        case Space::weighted: return {kWr * c.r, kWg * c.g, kWb * c.b, a};
        case Space::linear: return {linear_[c.r], linear_[c.g], linear_[c.b], a};
        case Space::lab: {
            const color::Vec3 lab = color::srgb8_to_lab(c.r, c.g, c.b);
            return {float(lab[0]), float(lab[1]), float(lab[2]), a};
        }
    }
    return {};
}

Rgba8 SpaceMap::to_rgba(const Point& p) const {
    const std::uint8_t a = alpha_ ? round_clamp(p[3] / alpha_scale_) : 255;
    switch (space_) {
        case Space::rgb: return {round_clamp(p[0]), round_clamp(p[1]), round_clamp(p[2]), a};
        case Space::weighted:
            return {round_clamp(p[0] / kWr), round_clamp(p[1] / kWg), round_clamp(p[2] / kWb), a};
        case Space::linear:
            return {linear_to_srgb8(p[0] / 255.0), linear_to_srgb8(p[1] / 255.0),
                    linear_to_srgb8(p[2] / 255.0), a};
        case Space::lab: {
            const color::Vec3 s = color::lab_to_srgb({p[0], p[1], p[2]});
            return {round_clamp(s[0] * 255), round_clamp(s[1] * 255), round_clamp(s[2] * 255), a};
        }
    }
    return {};
}

}  // namespace imgtool::quantize
