// Colour differences between two CIE L*a*b* colours.
//   ΔE*76  = Euclidean distance in L*a*b* (CIE 15:2004, 8.2.4).
//   ΔE*94  = CIE 116-1995, graphic-arts weights kL = 1, K1 = 0.045, K2 = 0.015 (reference = lab1).
//   ΔE00   = CIEDE2000, CIE 142-2001, implemented after Sharma, Wu & Dalal (2005), eqs. (1)–(21).
#pragma once

#include "color/color_math.hpp"
#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::color {

double delta_e76(const Vec3& lab1, const Vec3& lab2);
double delta_e94(const Vec3& lab1, const Vec3& lab2);
double delta_e2000(const Vec3& lab1, const Vec3& lab2, double kL = 1, double kC = 1,
                   double kH = 1);

struct DeltaEStats {
    double mean = 0, p95 = 0, max = 0;
    std::size_t pixels = 0;
};

// ΔE00 per pixel between two RGB(A) images of equal size whose samples are sRGB-encoded
// (any sample type; float is taken as encoded [0, 1]); alpha is ignored. Lab is D65-relative.
Result<DeltaEStats> delta_e2000_stats(ConstImageView a, ConstImageView b);

}  // namespace imgtool::color
