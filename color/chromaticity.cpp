#include "color/chromaticity.hpp"

namespace imgtool::color {

Vec3 xy_to_xyz(Chromaticity c, double Y) {
    if (c.y == 0) return {0, 0, 0};
    return {c.x * Y / c.y, Y, (1 - c.x - c.y) * Y / c.y};
}

Vec3 xyz_to_xyy(const Vec3& xyz, Chromaticity black_white) {
    const double sum = xyz[0] + xyz[1] + xyz[2];
    if (sum == 0) return {black_white.x, black_white.y, 0};
    return {xyz[0] / sum, xyz[1] / sum, xyz[1]};
}

Vec3 xyy_to_xyz(const Vec3& xyy) { return xy_to_xyz({xyy[0], xyy[1]}, xyy[2]); }

Chromaticity xyz_to_xy(const Vec3& xyz) {
    const Vec3 v = xyz_to_xyy(xyz);
    return {v[0], v[1]};
}

Chromaticity xy_to_uv(Chromaticity c) {
    // u' = 4x / (−2x + 12y + 3), v' = 9y / (−2x + 12y + 3)
    const double d = -2 * c.x + 12 * c.y + 3;
    return {4 * c.x / d, 9 * c.y / d};
}

Mat3 bradford(Chromaticity from, Chromaticity to) {
    // Bradford cone response matrix (Lam 1985; as used by ICC v4 and lcms2).
    constexpr Mat3 kB{{{{0.8951, 0.2664, -0.1614},
                        {-0.7502, 1.7135, 0.0367},
                        {0.0389, -0.0685, 1.0296}}}};
    const Vec3 s = kB * xy_to_xyz(from);
    const Vec3 d = kB * xy_to_xyz(to);
    return inverse(kB) * Mat3::diagonal({d[0] / s[0], d[1] / s[1], d[2] / s[2]}) * kB;
}

}  // namespace imgtool::color
