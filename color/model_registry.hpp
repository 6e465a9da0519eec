// The one set of colour-space / colour-model names used everywhere (library, CLI, OCIO config,
// docs), and conversion of single colour values between any two of them.
//
// Conversions go through CIE XYZ: RGB spaces by their derived matrices and transfer functions
// (rgb_space.hpp), xyY/Lab/LCh by CIE formulas (Lab relative to D65), and the device models of
// the course — cmy, cmyk, hls, hsv, ycbcr601, ycbcr709, rgb565, rgb555 — as representations of
// sRGB-encoded values (device_models.hpp). srgb8 is sRGB with components 0..255.
//
// The models are, in this order: srgb8; one model per RGB space of the colour-space registry
// (rgb_space.hpp's kColorSpaceScience, in tag order; name, description and space taken from it);
// then xyz and the models without a tag. The enumerators of the RGB models are defined by their
// tags, so the two lists cannot disagree.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "color/core/color_space.hpp"
#include "color/core/error.hpp"
#include "color/rgb_space.hpp"

namespace imgtool::color {

namespace detail {
// srgb8 comes first, then the RGB spaces in tag order. A tag that is no RGB space does not
// compile (the throw is not a constant expression).
constexpr std::uint8_t rgb_model_value(ColorSpace cs) {
    if (!is_rgb_space(cs)) throw "rgb_model_value: not an RGB space";
    return std::uint8_t(1 + rgb_space_index(cs));
}
}  // namespace detail

enum class ColorModel : std::uint8_t {
    srgb8 = 0,
    srgb = detail::rgb_model_value(ColorSpace::srgb),
    linear_srgb = detail::rgb_model_value(ColorSpace::linear_srgb),
    adobe_rgb = detail::rgb_model_value(ColorSpace::adobe_rgb),
    p3 = detail::rgb_model_value(ColorSpace::p3),
    rec2020 = detail::rgb_model_value(ColorSpace::rec2020),
    acescg = detail::rgb_model_value(ColorSpace::acescg),
    cie_rgb = detail::rgb_model_value(ColorSpace::cie_rgb),
    cie_rgb_course = detail::rgb_model_value(ColorSpace::cie_rgb_course),
    xyz = std::uint8_t(1 + kRgbSpaceCount),
    xyy, lab, lch, cmy, cmyk, hls, hsv, ycbcr601, ycbcr709, rgb565, rgb555,
};
inline constexpr std::size_t kColorModelCount = std::size_t(ColorModel::rgb555) + 1;

struct ColorModelInfo {
    ColorModel id;
    std::string_view name;
    std::string_view description;
    int components;                               // 1 (packed), 3 or 4
    std::array<std::string_view, 4> labels;       // component names
    std::optional<ColorSpace> rgb;                // for the RGB spaces (srgb8: srgb)
    bool bounded;                                 // values outside the model's range are invalid
};

// Every model, in ColorModel order (color_models()[k].id == ColorModel(k)).
std::span<const ColorModelInfo> color_models();
const ColorModelInfo& model_info(ColorModel m);
std::optional<ColorModel> parse_color_model(std::string_view name);
// "srgb8, srgb, ..." for error messages and --help.
std::string model_name_list();

struct ColorValue {
    std::array<double, 4> v{};
    int n = 3;
};

struct ConvertedColor {
    ColorValue value;
    bool in_gamut = true;  // false: the colour lies outside the target's gamut (bounded models);
                           // the value is then clipped for srgb8/rgb565/rgb555/hls/hsv and
                           // reported unclipped otherwise
};

// Options of the device models.
struct ModelOptions {
    double ucr = 1.0;           // CMYK under-colour removal fraction
    double gamut_tolerance = 1e-9;  // slack on [0, 1] before a value counts as out of gamut
};

// The XYZ (D65-relative, white Y = 1) of a value; validates its component count and ranges
// (rgb565/rgb555 must be integers that fit 16/15 bits).
Result<Vec3> to_xyz(const ColorValue& value, ColorModel from, const ModelOptions& opt = {});
ConvertedColor from_xyz(const Vec3& xyz, ColorModel to, const ModelOptions& opt = {});
Result<ConvertedColor> convert_color(const ColorValue& value, ColorModel from, ColorModel to,
                                     const ModelOptions& opt = {});

}  // namespace imgtool::color
