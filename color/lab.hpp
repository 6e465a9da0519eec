// CIE 1976 L*a*b* and its cylindrical form LCh (CIE 15:2004, 8.2.1):
//   L* = 116 f(Y/Yn) − 16, a* = 500 (f(X/Xn) − f(Y/Yn)), b* = 200 (f(Y/Yn) − f(Z/Zn)),
//   f(t) = t^(1/3) for t > (6/29)³, else t / (3 (6/29)²) + 4/29.
//   C*ab = √(a*² + b*²), h_ab = atan2(b*, a*) in degrees [0, 360).
// The reference white is selectable (default D65, the white of the sRGB family; use D50 with
// Bradford adaptation to match ICC/lcms2 conventions).
#pragma once

#include <cstdint>

#include "color/chromaticity.hpp"
#include "color/color_math.hpp"

namespace imgtool::color {

Vec3 xyz_to_lab(const Vec3& xyz, Chromaticity white = kWhiteD65);
Vec3 lab_to_xyz(const Vec3& lab, Chromaticity white = kWhiteD65);
Vec3 lab_to_lch(const Vec3& lab);  // (L, C, h°); h = 0 for C = 0
Vec3 lch_to_lab(const Vec3& lch);

// Encoded sRGB (IEC 61966-2-1, [0, 1] nominal) → L*a*b* relative to D65 without adaptation.
Vec3 srgb_to_lab(const Vec3& srgb);
Vec3 lab_to_srgb(const Vec3& lab);
// 8-bit sRGB → L*a*b* (D65), through a 256-entry linearisation table.
Vec3 srgb8_to_lab(std::uint8_t r, std::uint8_t g, std::uint8_t b);

}  // namespace imgtool::color
