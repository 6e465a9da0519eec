// The colour-space tag an Image carries. The tag says how to interpret the samples; it never
// changes them. Names are the CLI's and the files' spelling.
//
// This header is the naming half of the one colour-space registry: the tag, its project-wide
// name and the names OpenImageIO uses for it, one row per tag in kColorSpaceNames. The science
// half (primaries, white, transfer curve, derived matrices, OCIO name) is color/rgb_space.hpp's
// kColorSpaceScience, keyed by the same tag; the image core stays free of colour science.
//
// To add a space: append a tag (values are stored in .itc files: never renumber), a row here and
// a row in color/rgb_space.hpp; both tables check at compile time that row k is ColorSpace(k),
// and the RGB colour models (color/model_registry.hpp) follow by themselves.
#pragma once

#include <array>
#include <cstddef>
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
inline constexpr std::size_t kColorSpaceCount = std::size_t(kLastColorSpace) + 1;

struct ColorSpaceNames {
    ColorSpace id;
    std::string_view name;       // the project-wide name (CLI, imgtool:ColorSpace, OCIO config)
    std::string_view oiio_name;  // written to "oiio:ColorSpace"; empty: OpenImageIO has none
    // Further "oiio:ColorSpace" values read as this tag (compared ignoring ASCII case, as are
    // `name` and `oiio_name`); unused slots are empty.
    std::array<std::string_view, 4> oiio_aliases;
};

inline constexpr std::array<ColorSpaceNames, kColorSpaceCount> kColorSpaceNames{{
    {ColorSpace::unknown, "unknown", "", {}},
    {ColorSpace::srgb, "srgb", "sRGB", {"srgb_texture", "srgb_rec709_scene"}},
    {ColorSpace::linear_srgb, "linear-srgb", "Linear", {"lin_srgb", "lin_rec709", "scene_linear"}},
    {ColorSpace::xyz, "xyz", "CIEXYZ", {"lin_ciexyzd65"}},
    // No OpenImageIO name of their own: only the imgtool:ColorSpace tag is written.
    {ColorSpace::adobe_rgb, "adobe-rgb", "", {}},
    {ColorSpace::p3, "p3", "", {}},
    {ColorSpace::rec2020, "rec2020", "", {}},
    {ColorSpace::acescg, "acescg", "", {}},
    {ColorSpace::cie_rgb, "cie-rgb", "", {}},
    {ColorSpace::cie_rgb_course, "cie-rgb-course", "", {}},
}};

namespace detail {
constexpr bool color_space_names_are_ordered() {
    for (std::size_t k = 0; k < kColorSpaceNames.size(); ++k)
        if (kColorSpaceNames[k].id != ColorSpace(k) || kColorSpaceNames[k].name.empty()) return false;
    return true;
}
constexpr bool color_space_names_are_distinct() {
    for (std::size_t a = 0; a < kColorSpaceNames.size(); ++a)
        for (std::size_t b = a + 1; b < kColorSpaceNames.size(); ++b)
            if (kColorSpaceNames[a].name == kColorSpaceNames[b].name) return false;
    return true;
}
}  // namespace detail
static_assert(detail::color_space_names_are_ordered(),
              "kColorSpaceNames: row k must describe ColorSpace(k) and have a name");
static_assert(detail::color_space_names_are_distinct(), "kColorSpaceNames: names must differ");

// The tag's name row; a value beyond kLastColorSpace gets the "unknown" row.
constexpr const ColorSpaceNames& color_space_names(ColorSpace cs) {
    const auto k = std::size_t(cs);
    return kColorSpaceNames[k < kColorSpaceCount ? k : 0];
}

std::string_view to_string(ColorSpace cs);
// The tag of an exact project-wide name (no aliases, case-sensitive).
std::optional<ColorSpace> parse_color_space(std::string_view name);

// The tag OpenImageIO's "oiio:ColorSpace" attribute maps to ("sRGB" -> srgb, "Linear" ->
// linear-srgb, ...): a row's oiio_name, oiio_aliases or name, ignoring ASCII case; unknown when
// the attribute is empty or not recognised.
ColorSpace color_space_from_oiio(std::string_view oiio_name);
// The attribute value to write for a tag, empty for unknown and tags OpenImageIO has no name for.
std::string_view color_space_to_oiio(ColorSpace cs);

}  // namespace imgtool
