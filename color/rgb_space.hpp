// Linear RGB colour spaces defined by the chromaticities of their primaries and white point.
// The RGB→XYZ matrix is derived, never typed in (SMPTE RP 177-1993, 3.3):
//   C = [x_r/y_r x_g/y_g x_b/y_b; 1 1 1; z_r/y_r z_g/y_g z_b/y_b],  S = C⁻¹ · W,
//   M = C · diag(S), so that RGB = (1, 1, 1) maps to the white point W with Y = 1.
// Each named space also carries its encoding (transfer function); its `to_xyz`/`from_xyz` act
// on linear values.
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "color/chromaticity.hpp"
#include "color/color_math.hpp"
#include "color/transfer.hpp"

namespace imgtool::color {

struct RgbPrimaries {
    Chromaticity red, green, blue, white;
};

Mat3 rgb_to_xyz_matrix(const RgbPrimaries& p);

enum class RgbSpaceId : std::uint8_t {
    srgb,            // IEC 61966-2-1: Rec.709 primaries, D65, sRGB curve
    linear_srgb,     // the same, linear
    cie_rgb,         // CIE 1931 RGB: monochromatic 700 / 546.1 / 435.8 nm, white E, linear
    cie_rgb_course,  // CIE RGB with the course notes' rounded XYZ→RGB matrix
    adobe_rgb,       // Adobe RGB (1998): D65, γ = 563/256
    p3,              // Display P3: DCI-P3 primaries, D65, sRGB curve
    rec2020,         // ITU-R BT.2020: D65, BT.709-shaped OETF
    acescg,          // ACEScg (S-2014-004): AP1 primaries, ACES white, linear
};

struct RgbSpace {
    RgbSpaceId id;
    std::string_view name;         // the project-wide name, e.g. "adobe-rgb"
    std::string_view description;  // one line for --help and docs
    RgbPrimaries primaries;        // for cie-rgb-course: chromaticities of its matrix's columns
    Transfer transfer;
    Mat3 to_xyz, from_xyz;  // linear RGB ↔ XYZ (Y of white = 1)
};

const RgbSpace& rgb_space(RgbSpaceId id);
std::span<const RgbSpace> rgb_spaces();
const RgbSpace* find_rgb_space(std::string_view name);

// The chromaticities CIE 1931 adopted for its monochromatic primaries 700, 546.1 and 435.8 nm
// (the coefficients of the 1931 RGB→XYZ transformation, 0.49/0.17697/0, 0.31/0.81240/0.01,
// 0.20/0.01063/0.99, normalised). The spectral locus of the CMF table passes within 1e-4 of each
// (tested); the 5 nm table interpolated at 546.1/435.8 nm alone would shift the derived matrix by
// up to 1.2e-3, more than the 3 decimals the classic matrix is known to.
inline constexpr Chromaticity kCieRgbPrimaries[3] = {
    {0.73467, 0.26533}, {0.27376, 0.71741}, {0.16658, 0.00886}};

// The matrix XYZ→RGB printed in the course notes for CIE RGB (3 decimals, rounded).
Mat3 course_cie_xyz_to_rgb();

// Convert linear RGB between two spaces, adapting the white with Bradford when they differ.
Mat3 rgb_to_rgb_matrix(const RgbSpace& from, const RgbSpace& to);

}  // namespace imgtool::color
