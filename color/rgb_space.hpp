// The colour-space registry's science half, and the linear RGB spaces it defines by the
// chromaticities of their primaries and white point.
//
// kColorSpaceScience has one row per ColorSpace tag (color/core/color_space.hpp holds the names),
// row k for ColorSpace(k), checked at compile time: what kind of space the tag is, and for the RGB
// spaces their primaries, white, transfer curve and the name of the space in the shipped
// OpenColorIO config (data/ocio/config.ocio, checked by tests/color/space_registry_test.cpp).
// Everything else is derived from it: the RgbSpace objects below (with their matrices), the RGB
// colour models of color/model_registry.hpp, the names image_color.hpp accepts.
//
// The RGB→XYZ matrix is derived, never typed in (SMPTE RP 177-1993, 3.3):
//   C = [x_r/y_r x_g/y_g x_b/y_b; 1 1 1; z_r/y_r z_g/y_g z_b/y_b],  S = C⁻¹ · W,
//   M = C · diag(S), so that RGB = (1, 1, 1) maps to the white point W with Y = 1.
// The one exception is cie-rgb-course, defined by the course notes' printed XYZ→RGB matrix; its
// "primaries" are the chromaticities of that matrix's inverse's columns.
// Each RGB space also carries its encoding (transfer function); its `to_xyz`/`from_xyz` act
// on linear values.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

#include "color/chromaticity.hpp"
#include "color/color_math.hpp"
#include "color/core/color_space.hpp"
#include "color/transfer.hpp"

namespace imgtool::color {

struct RgbPrimaries {
    Chromaticity red, green, blue, white;
};

Mat3 rgb_to_xyz_matrix(const RgbPrimaries& p);

// The chromaticities CIE 1931 adopted for its monochromatic primaries 700, 546.1 and 435.8 nm
// (the coefficients of the 1931 RGB→XYZ transformation, 0.49/0.17697/0, 0.31/0.81240/0.01,
// 0.20/0.01063/0.99, normalised). The spectral locus of the CMF table passes within 1e-4 of each
// (tested); the 5 nm table interpolated at 546.1/435.8 nm alone would shift the derived matrix by
// up to 1.2e-3, more than the 3 decimals the classic matrix is known to.
inline constexpr Chromaticity kCieRgbPrimaries[3] = {
    {0.73467, 0.26533}, {0.27376, 0.71741}, {0.16658, 0.00886}};

// The matrix XYZ→RGB printed in the course notes for CIE RGB (chapter "Farbmodelle", 3 decimals,
// rounded).
inline constexpr Mat3 kCourseCieXyzToRgb{
    {{{2.365, -0.875, -0.468}, {-0.503, 1.392, 0.086}, {0.005, -0.014, 1.009}}}};
Mat3 course_cie_xyz_to_rgb();  // kCourseCieXyzToRgb

enum class SpaceKind : std::uint8_t {
    none,  // "unknown": no colorimetry
    xyz,   // CIE 1931 XYZ, D65-relative (white Y = 1)
    rgb,   // an RGB space: primaries, white and transfer below
};

// One row of the registry's science half.
struct ColorSpaceScience {
    ColorSpace id;
    SpaceKind kind;
    std::string_view description;  // one line for --help and docs
    RgbPrimaries primaries{};       // rgb rows (cie-rgb-course: computed from its matrix)
    Transfer transfer{};
    const Mat3* given_from_xyz = nullptr;  // a typed-in XYZ→RGB matrix instead of the primaries
    std::string_view ocio_name{};          // the space's name in the shipped OCIO config, or empty
};

namespace detail {
// An RGB row; the OCIO config names the space as the project does.
constexpr ColorSpaceScience rgb_row(ColorSpace id, std::string_view description, RgbPrimaries p,
                                    Transfer t) {
    return {id, SpaceKind::rgb, description, p, t, nullptr, color_space_names(id).name};
}
inline constexpr Chromaticity kR709{0.64, 0.33}, kG709{0.30, 0.60}, kB709{0.15, 0.06};
}  // namespace detail

inline constexpr std::array<ColorSpaceScience, kColorSpaceCount> kColorSpaceScience{{
    {ColorSpace::unknown, SpaceKind::none, "nothing known about the encoding"},
    detail::rgb_row(ColorSpace::srgb, "sRGB (IEC 61966-2-1), encoded",
                    {detail::kR709, detail::kG709, detail::kB709, kWhiteD65}, Transfer::srgb()),
    detail::rgb_row(ColorSpace::linear_srgb, "sRGB / Rec.709 primaries, D65, linear",
                    {detail::kR709, detail::kG709, detail::kB709, kWhiteD65}, Transfer::linear()),
    {ColorSpace::xyz, SpaceKind::xyz, "CIE 1931 XYZ (D65 white has Y = 1)", {}, {}, nullptr,
     color_space_names(ColorSpace::xyz).name},
    detail::rgb_row(ColorSpace::adobe_rgb, "Adobe RGB (1998), D65, gamma 563/256, encoded",
                    {{0.64, 0.33}, {0.21, 0.71}, {0.15, 0.06}, kWhiteD65},
                    Transfer::pure_gamma(563.0 / 256.0)),
    detail::rgb_row(ColorSpace::p3, "Display P3: DCI-P3 primaries, D65, sRGB curve, encoded",
                    {{0.680, 0.320}, {0.265, 0.690}, {0.150, 0.060}, kWhiteD65},
                    Transfer::srgb()),
    detail::rgb_row(ColorSpace::rec2020, "ITU-R BT.2020, D65, BT.709/2020 OETF, encoded",
                    {{0.708, 0.292}, {0.170, 0.797}, {0.131, 0.046}, kWhiteD65},
                    Transfer::rec709()),
    detail::rgb_row(ColorSpace::acescg, "ACEScg (S-2014-004): AP1 primaries, ACES white, linear",
                    {{0.713, 0.293}, {0.165, 0.830}, {0.128, 0.044}, kWhiteAces},
                    Transfer::linear()),
    detail::rgb_row(ColorSpace::cie_rgb,
                    "CIE 1931 RGB: primaries 700 / 546.1 / 435.8 nm, white E, linear",
                    {kCieRgbPrimaries[0], kCieRgbPrimaries[1], kCieRgbPrimaries[2], kWhiteE},
                    Transfer::linear()),
    {ColorSpace::cie_rgb_course, SpaceKind::rgb,
     "CIE 1931 RGB with the course notes' rounded XYZ->RGB matrix, linear", {},
     Transfer::linear(), &kCourseCieXyzToRgb, color_space_names(ColorSpace::cie_rgb_course).name},
}};

namespace detail {
constexpr bool science_rows_are_ordered() {
    for (std::size_t k = 0; k < kColorSpaceScience.size(); ++k)
        if (kColorSpaceScience[k].id != ColorSpace(k)) return false;
    return true;
}
}  // namespace detail
static_assert(detail::science_rows_are_ordered(),
              "kColorSpaceScience: row k must describe ColorSpace(k)");

// Whether a tag names an RGB space, and how many RGB spaces there are.
constexpr bool is_rgb_space(ColorSpace cs) {
    return std::size_t(cs) < kColorSpaceCount &&
           kColorSpaceScience[std::size_t(cs)].kind == SpaceKind::rgb;
}
inline constexpr std::size_t kRgbSpaceCount = [] {
    std::size_t n = 0;
    for (const ColorSpaceScience& s : kColorSpaceScience) n += s.kind == SpaceKind::rgb;
    return n;
}();
// The position of an RGB tag among the RGB rows (tag order): rgb_spaces()[rgb_space_index(cs)].
constexpr std::size_t rgb_space_index(ColorSpace cs) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < std::size_t(cs); ++k)
        n += kColorSpaceScience[k].kind == SpaceKind::rgb;
    return n;
}


// An RGB space of the registry with its derived matrices.
struct RgbSpace {
    ColorSpace id;
    std::string_view name;         // the project-wide name, e.g. "adobe-rgb" (to_string(id))
    std::string_view description;  // kColorSpaceScience's
    RgbPrimaries primaries;        // for cie-rgb-course: chromaticities of its matrix's columns
    Transfer transfer;
    Mat3 to_xyz, from_xyz;   // linear RGB ↔ XYZ (Y of white = 1)
    std::string_view ocio_name;  // kColorSpaceScience's
};

// The space of an RGB tag. Precondition: is_rgb_space(id) (a programming error otherwise:
// aborts); find_rgb_space(tag) is the lookup for tags read from files.
const RgbSpace& rgb_space(ColorSpace id);
// The space of a tag, nullptr when the tag is not an RGB space (unknown, xyz).
const RgbSpace* find_rgb_space(ColorSpace id);
// The RGB spaces in tag order.
std::span<const RgbSpace> rgb_spaces();
// The space of an exact project-wide name (parse_color_space, then the tag), or nullptr.
const RgbSpace* find_rgb_space(std::string_view name);

// Convert linear RGB between two spaces, adapting the white with Bradford when they differ.
Mat3 rgb_to_rgb_matrix(const RgbSpace& from, const RgbSpace& to);

}  // namespace imgtool::color
