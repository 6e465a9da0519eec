// Colour-space tag names and their mapping to OpenImageIO's "oiio:ColorSpace" attribute.
#include "color/core/color_space.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace imgtool {

std::string_view to_string(ColorSpace cs) {
    switch (cs) {
        case ColorSpace::unknown: return "unknown";
        case ColorSpace::srgb: return "srgb";
        case ColorSpace::linear_srgb: return "linear-srgb";
        case ColorSpace::xyz: return "xyz";
        case ColorSpace::adobe_rgb: return "adobe-rgb";
        case ColorSpace::p3: return "p3";
        case ColorSpace::rec2020: return "rec2020";
        case ColorSpace::acescg: return "acescg";
        case ColorSpace::cie_rgb: return "cie-rgb";
        case ColorSpace::cie_rgb_course: return "cie-rgb-course";
    }
    return "unknown";
}

std::optional<ColorSpace> parse_color_space(std::string_view name) {
    for (int v = 0; v <= int(kLastColorSpace); ++v) {
        if (name == to_string(ColorSpace(v))) return ColorSpace(v);
    }
    return std::nullopt;
}

ColorSpace color_space_from_oiio(std::string_view oiio_name) {
    std::string n(oiio_name);
    std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
    if (n == "srgb" || n == "srgb_texture" || n == "srgb_rec709_scene") return ColorSpace::srgb;
    if (n == "linear" || n == "lin_srgb" || n == "lin_rec709" || n == "scene_linear" ||
        n == "linear-srgb")
        return ColorSpace::linear_srgb;
    if (n == "xyz" || n == "ciexyz" || n == "lin_ciexyzd65") return ColorSpace::xyz;
    return ColorSpace::unknown;
}

std::string_view color_space_to_oiio(ColorSpace cs) {
    switch (cs) {
        case ColorSpace::unknown: return "";
        case ColorSpace::srgb: return "sRGB";
        case ColorSpace::linear_srgb: return "Linear";
        case ColorSpace::xyz: return "CIEXYZ";
        // No OpenImageIO name of its own: only the imgtool:ColorSpace tag is written.
        case ColorSpace::adobe_rgb:
        case ColorSpace::p3:
        case ColorSpace::rec2020:
        case ColorSpace::acescg:
        case ColorSpace::cie_rgb:
        case ColorSpace::cie_rgb_course: return "";
    }
    return "";
}

}  // namespace imgtool
