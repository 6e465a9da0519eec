// Colour-space tag names and their mapping to OpenImageIO's "oiio:ColorSpace" attribute, all
// read from kColorSpaceNames (color_space.hpp).
#include "color/core/color_space.hpp"

namespace imgtool {
namespace {

bool equal_ignoring_case(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
        if (lower(a[i]) != lower(b[i])) return false;
    }
    return true;
}

}  // namespace

std::string_view to_string(ColorSpace cs) { return color_space_names(cs).name; }

std::optional<ColorSpace> parse_color_space(std::string_view name) {
    for (const ColorSpaceNames& row : kColorSpaceNames)
        if (name == row.name) return row.id;
    return std::nullopt;
}

ColorSpace color_space_from_oiio(std::string_view oiio_name) {
    if (oiio_name.empty()) return ColorSpace::unknown;
    for (const ColorSpaceNames& row : kColorSpaceNames) {
        if (equal_ignoring_case(oiio_name, row.name) ||
            (!row.oiio_name.empty() && equal_ignoring_case(oiio_name, row.oiio_name)))
            return row.id;
        for (std::string_view alias : row.oiio_aliases)
            if (!alias.empty() && equal_ignoring_case(oiio_name, alias)) return row.id;
    }
    return ColorSpace::unknown;
}

std::string_view color_space_to_oiio(ColorSpace cs) { return color_space_names(cs).oiio_name; }

}  // namespace imgtool
