#include "color/rgb_space.hpp"

#include <array>
#include <cstdlib>

namespace imgtool::color {

Mat3 rgb_to_xyz_matrix(const RgbPrimaries& p) {
    const Chromaticity prim[3] = {p.red, p.green, p.blue};
    Mat3 c;
    for (int k = 0; k < 3; ++k) {
        const Vec3 xyz = xy_to_xyz(prim[k]);  // (x/y, 1, z/y)
        for (int row = 0; row < 3; ++row) c[row][k] = xyz[std::size_t(row)];
    }
    const Vec3 s = inverse(c) * xy_to_xyz(p.white);
    for (int row = 0; row < 3; ++row)
        for (int k = 0; k < 3; ++k) c[row][k] *= s[std::size_t(k)];
    return c;
}

Mat3 course_cie_xyz_to_rgb() { return kCourseCieXyzToRgb; }

namespace {

RgbSpace make(const ColorSpaceScience& row) {
    RgbSpace s{row.id, to_string(row.id), row.description, row.primaries, row.transfer, {}, {},
               row.ocio_name};
    if (row.given_from_xyz) {
        // A typed-in XYZ→RGB matrix: its inverse's columns are the primaries, its image of
        // RGB = (1, 1, 1) the white.
        s.from_xyz = *row.given_from_xyz;
        s.to_xyz = inverse(s.from_xyz);
        Chromaticity* prim[3] = {&s.primaries.red, &s.primaries.green, &s.primaries.blue};
        for (int k = 0; k < 3; ++k)
            *prim[k] = xyz_to_xy({s.to_xyz[0][k], s.to_xyz[1][k], s.to_xyz[2][k]});
        s.primaries.white = xyz_to_xy(s.to_xyz * Vec3{1, 1, 1});
    } else {
        s.to_xyz = rgb_to_xyz_matrix(row.primaries);
        s.from_xyz = inverse(s.to_xyz);
    }
    return s;
}

const std::array<RgbSpace, kRgbSpaceCount>& table() {
    static const std::array<RgbSpace, kRgbSpaceCount> spaces = [] {
        std::array<RgbSpace, kRgbSpaceCount> t{};
        for (const ColorSpaceScience& row : kColorSpaceScience)
            if (row.kind == SpaceKind::rgb) t[rgb_space_index(row.id)] = make(row);
        return t;
    }();
    return spaces;
}

}  // namespace

std::span<const RgbSpace> rgb_spaces() { return table(); }

const RgbSpace* find_rgb_space(ColorSpace id) {
    if (!is_rgb_space(id)) return nullptr;
    return &table()[rgb_space_index(id)];
}

const RgbSpace& rgb_space(ColorSpace id) {
    const RgbSpace* s = find_rgb_space(id);
    if (!s) std::abort();  // precondition: an RGB tag (see rgb_space.hpp)
    return *s;
}

const RgbSpace* find_rgb_space(std::string_view name) {
    const auto tag = parse_color_space(name);
    return tag ? find_rgb_space(*tag) : nullptr;
}

Mat3 rgb_to_rgb_matrix(const RgbSpace& from, const RgbSpace& to) {
    const Chromaticity wf = from.primaries.white, wt = to.primaries.white;
    const bool same_white = std::fabs(wf.x - wt.x) < 1e-9 && std::fabs(wf.y - wt.y) < 1e-9;
    const Mat3 adapt = same_white ? Mat3::identity() : bradford(wf, wt);
    return to.from_xyz * adapt * from.to_xyz;
}

}  // namespace imgtool::color
