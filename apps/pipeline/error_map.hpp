// The error map of a pipeline row: the CIEDE2000 difference (ΔE00, CIE 142-2001) of every
// pixel between input and decoded image, drawn through a fixed colour ramp so that maps of
// different codecs and inputs can be compared by eye. The ramp is piecewise linear in ΔE00
// between these stops (one step per doubling, so small and large errors both show):
//
//   ΔE00   0       1          2           4            8             ≥ 16
//          black   dark blue  purple      crimson      orange        pale yellow
//
// ΔE00 ≈ 1 is about a just-noticeable difference, 2–4 visible side by side, above 8 obvious.
// Values of 16 and above are clamped (the maximum in the table says how far they go).
#pragma once

#include <array>
#include <cstdint>

#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::pipeline {

struct RampStop {
    double delta_e;
    std::array<std::uint8_t, 3> rgb;  // sRGB-encoded
};
inline constexpr std::array<RampStop, 6> kErrorRamp = {{{0, {0, 0, 0}},
                                                        {1, {0, 0, 160}},
                                                        {2, {128, 0, 192}},
                                                        {4, {224, 0, 64}},
                                                        {8, {255, 128, 0}},
                                                        {16, {255, 255, 128}}}};

// The ramp's colour of one ΔE00 value (NaN: the top colour).
std::array<std::uint8_t, 3> ramp_color(double delta_e);

// The heat image of a one-channel float ΔE00 map: uint8 RGB, sRGB-tagged, same size.
Result<Image> error_heat_image(ConstImageView delta_e_map);

// A legend of the ramp: the colour bar with the stop values ("dE00 0 1 2 4 8 16+") under it,
// uint8 RGB sRGB (drawn with apps/label_font.hpp).
Result<Image> error_ramp_legend();

}  // namespace imgtool::pipeline
