// The colour-space tag an Image carries. The tag says how to interpret the samples; it never
// changes them. The colour issue extends this list; names are the CLI's and the files' spelling.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace imgtool {

enum class ColorSpace : std::uint8_t {
    unknown,      // "unknown": nothing is known about the encoding
    srgb,         // "srgb": sRGB primaries, D65, the IEC 61966-2-1 transfer curve
    linear_srgb,  // "linear-srgb": sRGB / Rec.709 primaries, D65, linear light
    xyz,          // "xyz": CIE 1931 XYZ (D65 white has Y = 1)
    // The linear RGB family of color/rgb_space.hpp (values appended: stored in .itc files).
    adobe_rgb,       // "adobe-rgb": Adobe RGB (1998), D65, gamma 563/256
    p3,              // "p3": Display P3, D65, sRGB curve
    rec2020,         // "rec2020": ITU-R BT.2020, D65, BT.709/2020 OETF
    acescg,          // "acescg": ACEScg, AP1 primaries, ACES white, linear
    cie_rgb,         // "cie-rgb": CIE 1931 RGB, white E, linear
    cie_rgb_course,  // "cie-rgb-course": CIE RGB with the course notes' rounded matrix, linear
};

// The largest valid tag value (readers of stored tags check against it).
inline constexpr ColorSpace kLastColorSpace = ColorSpace::cie_rgb_course;

std::string_view to_string(ColorSpace cs);
std::optional<ColorSpace> parse_color_space(std::string_view name);

// The tag OpenImageIO's "oiio:ColorSpace" attribute maps to ("sRGB" -> srgb, "Linear" ->
// linear-srgb, ...), unknown when the attribute is empty or not recognised.
ColorSpace color_space_from_oiio(std::string_view oiio_name);
// The attribute value to write for a tag, empty for unknown.
std::string_view color_space_to_oiio(ColorSpace cs);

}  // namespace imgtool
