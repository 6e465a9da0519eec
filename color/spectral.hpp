// Spectral colour: the CIE 1931 2° standard observer (data/color/cie1931_2deg_5nm.csv, compiled
// into the library at build time) and the XYZ of monochromatic light, X = x̄(λ), Y = ȳ(λ),
// Z = z̄(λ) (CIE 15:2004, 7.1). Between the 5 nm samples the functions are interpolated with
// cubic Lagrange polynomials through the four nearest samples (CIE 167:2005 recommends
// interpolating tabulated CMFs with a third-order polynomial; linear interpolation is off by
// up to 1e-3 at the peaks).
#pragma once

#include <span>

#include "color/chromaticity.hpp"
#include "color/color_math.hpp"

namespace imgtool::color {

struct CmfSample {
    double wavelength_nm, xbar, ybar, zbar;
};

inline constexpr double kCmfFirstNm = 360, kCmfLastNm = 830, kCmfStepNm = 5;

// The tabulated samples, 360..830 nm in 5 nm steps (95 rows).
std::span<const CmfSample> cie1931_cmf();

// XYZ of unit-power monochromatic light at `nm` (360..830; outside: 0, 0, 0).
Vec3 spectral_xyz(double nm);
// Chromaticity of the spectral colour at `nm`.
Chromaticity spectral_chromaticity(double nm);

}  // namespace imgtool::color
