#include "color/rgb_space.hpp"

#include <array>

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

Mat3 course_cie_xyz_to_rgb() {
    // Course notes, chapter "Farbmodelle" (CIE RGB from XYZ), printed to 3 decimals.
    return {{{{2.365, -0.875, -0.468}, {-0.503, 1.392, 0.086}, {0.005, -0.014, 1.009}}}};
}

namespace {

RgbSpace make(RgbSpaceId id, std::string_view name, std::string_view description,
              RgbPrimaries p, Transfer t) {
    const Mat3 m = rgb_to_xyz_matrix(p);
    return {id, name, description, p, t, m, inverse(m)};
}

RgbSpace make_course_variant() {
    const Mat3 from = course_cie_xyz_to_rgb();
    const Mat3 to = inverse(from);
    RgbPrimaries p;
    Chromaticity* prim[3] = {&p.red, &p.green, &p.blue};
    for (int k = 0; k < 3; ++k) *prim[k] = xyz_to_xy({to[0][k], to[1][k], to[2][k]});
    p.white = xyz_to_xy(to * Vec3{1, 1, 1});
    return {RgbSpaceId::cie_rgb_course, "cie-rgb-course",
            "CIE 1931 RGB with the course notes' rounded XYZ->RGB matrix (linear)", p,
            Transfer::linear(), to, from};
}

std::array<RgbSpace, 8> build() {
    constexpr Chromaticity r709{0.64, 0.33}, g709{0.30, 0.60}, b709{0.15, 0.06};
    const RgbPrimaries srgb{r709, g709, b709, kWhiteD65};
    const RgbPrimaries cie{kCieRgbPrimaries[0], kCieRgbPrimaries[1], kCieRgbPrimaries[2],
                           kWhiteE};
    return {
        make(RgbSpaceId::srgb, "srgb", "sRGB (IEC 61966-2-1), encoded, float", srgb,
             Transfer::srgb()),
        make(RgbSpaceId::linear_srgb, "linear-srgb", "sRGB / Rec.709 primaries, D65, linear",
             srgb, Transfer::linear()),
        make(RgbSpaceId::cie_rgb, "cie-rgb",
             "CIE 1931 RGB: primaries 700 / 546.1 / 435.8 nm, white E, linear", cie,
             Transfer::linear()),
        make_course_variant(),
        make(RgbSpaceId::adobe_rgb, "adobe-rgb", "Adobe RGB (1998), D65, gamma 563/256",
             {{0.64, 0.33}, {0.21, 0.71}, {0.15, 0.06}, kWhiteD65},
             Transfer::pure_gamma(563.0 / 256.0)),
        make(RgbSpaceId::p3, "p3", "Display P3: DCI-P3 primaries, D65, sRGB curve",
             {{0.680, 0.320}, {0.265, 0.690}, {0.150, 0.060}, kWhiteD65}, Transfer::srgb()),
        make(RgbSpaceId::rec2020, "rec2020", "ITU-R BT.2020, D65, BT.709/2020 OETF",
             {{0.708, 0.292}, {0.170, 0.797}, {0.131, 0.046}, kWhiteD65}, Transfer::rec709()),
        make(RgbSpaceId::acescg, "acescg", "ACEScg: AP1 primaries, ACES white, linear",
             {{0.713, 0.293}, {0.165, 0.830}, {0.128, 0.044}, kWhiteAces}, Transfer::linear()),
    };
}

const std::array<RgbSpace, 8>& table() {
    static const std::array<RgbSpace, 8> spaces = build();
    return spaces;
}

}  // namespace

const RgbSpace& rgb_space(RgbSpaceId id) { return table()[static_cast<std::size_t>(id)]; }
std::span<const RgbSpace> rgb_spaces() { return table(); }

const RgbSpace* find_rgb_space(std::string_view name) {
    for (const RgbSpace& s : table())
        if (s.name == name) return &s;
    return nullptr;
}

Mat3 rgb_to_rgb_matrix(const RgbSpace& from, const RgbSpace& to) {
    const Chromaticity wf = from.primaries.white, wt = to.primaries.white;
    const bool same_white = std::fabs(wf.x - wt.x) < 1e-9 && std::fabs(wf.y - wt.y) < 1e-9;
    const Mat3 adapt = same_white ? Mat3::identity() : bradford(wf, wt);
    return to.from_xyz * adapt * from.to_xyz;
}

}  // namespace imgtool::color
