// Gamut: the range of colours a medium can produce (course notes, "Gamut").
//   Monitor: an RGB space; a colour is inside when its linear RGB lies in [0, 1]³.
//   Printer: a simple CMY press after Neugebauer (1937) with Demichel (1924) weights — the colour
//     of coverages (c, m, y) is Σ wᵢ XYZᵢ over the 8 overprints (paper, C, M, Y, CM, CY, MY, CMY),
//     wᵢ products of c_eff or (1 − c_eff) — and dot gain: the printed coverage grows as
//     c_eff = c + 4 g c (1 − c), i.e. by g at a 50 % tint (ISO 12647 "tone value increase").
// Mapping into an RGB gamut: clip the linear RGB to the cube, or keep CIE LCh lightness and hue
// and reduce chroma toward the neutral axis (bisection) until the colour fits.
#pragma once

#include <array>
#include <vector>

#include "color/chromaticity.hpp"
#include "color/rgb_space.hpp"

namespace imgtool::color {

// Inside when every linear RGB component is in [−tol, 1 + tol].
bool in_gamut(const Vec3& xyz, const RgbSpace& space, double tol = 1e-9);

// Signed distance to the RGB cube's surface, in linear RGB units: > 0 outside (how far the
// farthest component is outside [0, 1]), ≤ 0 inside (minus the distance to the nearest face).
double gamut_distance(const Vec3& xyz, const RgbSpace& space);

enum class GamutMapping { clip, chroma };
// XYZ of the mapped colour (in gamut up to 1e-9). Chroma mapping works in LCh with the space's
// white adapted to D65; lightness outside the space's range is clipped to black or white first.
Vec3 map_to_gamut(const Vec3& xyz, const RgbSpace& space, GamutMapping mapping);

// Area of the triangle of the primaries in CIE xy and in CIE 1976 u'v'.
double gamut_area_xy(const RgbSpace& space);
double gamut_area_uv(const RgbSpace& space);

struct PrinterModel {
    // XYZ of paper and the 7 overprints, order: paper, C, M, Y, CM (blue), CY (green),
    // MY (red), CMY. Defaults: illustrative inks on coated paper (sRGB values chosen to resemble
    // ISO coated stock), not a measured press.
    std::array<Vec3, 8> primaries;
    double dot_gain = 0.15;
    static PrinterModel typical();
};

Vec3 printer_xyz(const PrinterModel& printer, double c, double m, double y);
// The printer's gamut outline in xy: convex hull of the colours on the surface of the CMY cube.
std::vector<Chromaticity> printer_gamut_xy(const PrinterModel& printer);
// Area of a polygon (shoelace), for comparing outlines; `uv` converts the vertices to u'v' first.
double polygon_area(const std::vector<Chromaticity>& polygon, bool uv = false);

}  // namespace imgtool::color
