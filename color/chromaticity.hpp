// Chromaticity coordinates, white points and chromatic adaptation.
//   xyY:   x = X/(X+Y+Z), y = Y/(X+Y+Z)            (CIE 15:2004, 7.3)
//   u'v':  u' = 4X/(X+15Y+3Z), v' = 9Y/(X+15Y+3Z)   (CIE 1976 UCS, CIE 15:2004, 8.1)
//   Bradford: M_A = M_B⁻¹ · diag(ρ_d/ρ_s) · M_B with the Bradford cone matrix M_B (Lam 1985).
#pragma once

#include "color/color_math.hpp"

namespace imgtool::color {

struct Chromaticity {
    double x = 0, y = 0;
};

// Standard white points (CIE 15:2004 Table T.3, 4-decimal values used by the RGB standards).
inline constexpr Chromaticity kWhiteD65{0.3127, 0.3290};
inline constexpr Chromaticity kWhiteD50{0.3457, 0.3585};
inline constexpr Chromaticity kWhiteE{1.0 / 3.0, 1.0 / 3.0};
inline constexpr Chromaticity kWhiteAces{0.32168, 0.33767};  // SMPTE ST 2065-1 "ACES white"

// XYZ of a chromaticity with luminance Y (default 1). y = 0 gives (0, 0, 0).
Vec3 xy_to_xyz(Chromaticity c, double Y = 1.0);
// xyY of an XYZ colour. Black (X+Y+Z = 0) gets the chromaticity of `black_white`, Y = 0.
Vec3 xyz_to_xyy(const Vec3& xyz, Chromaticity black_white = kWhiteD65);
Vec3 xyy_to_xyz(const Vec3& xyy);
Chromaticity xyz_to_xy(const Vec3& xyz);
// CIE 1976 u'v' of a chromaticity.
Chromaticity xy_to_uv(Chromaticity c);

// Bradford chromatic adaptation matrix (XYZ → XYZ) from white `from` to white `to`.
Mat3 bradford(Chromaticity from, Chromaticity to);

}  // namespace imgtool::color
