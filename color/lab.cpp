#include "color/lab.hpp"

#include <cmath>
#include <numbers>

#include "color/rgb_space.hpp"
#include "color/transfer.hpp"

namespace imgtool::color {
namespace {

constexpr double kDelta = 6.0 / 29.0;
constexpr double kDelta3 = kDelta * kDelta * kDelta;  // (6/29)³ = 216/24389

double f(double t) {
    return t > kDelta3 ? std::cbrt(t) : t / (3 * kDelta * kDelta) + 4.0 / 29.0;
}
double f_inv(double t) { return t > kDelta ? t * t * t : 3 * kDelta * kDelta * (t - 4.0 / 29.0); }

}  // namespace

Vec3 xyz_to_lab(const Vec3& xyz, Chromaticity white) {
    const Vec3 w = xy_to_xyz(white);
    const double fx = f(xyz[0] / w[0]), fy = f(xyz[1] / w[1]), fz = f(xyz[2] / w[2]);
    return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

Vec3 lab_to_xyz(const Vec3& lab, Chromaticity white) {
    const Vec3 w = xy_to_xyz(white);
    const double fy = (lab[0] + 16) / 116;
    const double fx = fy + lab[1] / 500, fz = fy - lab[2] / 200;
    return {w[0] * f_inv(fx), w[1] * f_inv(fy), w[2] * f_inv(fz)};
}

Vec3 lab_to_lch(const Vec3& lab) {
    const double c = std::hypot(lab[1], lab[2]);
    double h = c == 0 ? 0 : std::atan2(lab[2], lab[1]) * 180 / std::numbers::pi;
    if (h < 0) h += 360;
    if (h >= 360) h -= 360;
    return {lab[0], c, h};
}

Vec3 lch_to_lab(const Vec3& lch) {
    const double h = lch[2] * std::numbers::pi / 180;
    return {lch[0], lch[1] * std::cos(h), lch[1] * std::sin(h)};
}

Vec3 srgb_to_lab(const Vec3& srgb) {
    const RgbSpace& s = rgb_space(ColorSpace::srgb);
    const Vec3 lin{srgb_decode(srgb[0]), srgb_decode(srgb[1]), srgb_decode(srgb[2])};
    return xyz_to_lab(s.to_xyz * lin);
}

Vec3 lab_to_srgb(const Vec3& lab) {
    const RgbSpace& s = rgb_space(ColorSpace::srgb);
    const Vec3 lin = s.from_xyz * lab_to_xyz(lab);
    return {srgb_encode(lin[0]), srgb_encode(lin[1]), srgb_encode(lin[2])};
}

Vec3 srgb8_to_lab(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    const double* lin = srgb8_to_linear_table_f64();
    return xyz_to_lab(rgb_space(ColorSpace::srgb).to_xyz * Vec3{lin[r], lin[g], lin[b]});
}

}  // namespace imgtool::color
