// Small fixed-size linear algebra for colour science: 3-vectors and 3×3 matrices in double
// precision (row-major, column vectors: y = M·x). Colour matrices are derived with these, never
// typed in, and whole-image code converts them to float once.
#pragma once

#include <array>
#include <cmath>

namespace imgtool::color {

using Vec3 = std::array<double, 3>;

struct Mat3 {
    std::array<Vec3, 3> m{};  // rows

    static constexpr Mat3 identity() { return {{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}}; }
    static constexpr Mat3 diagonal(const Vec3& d) {
        return {{{{d[0], 0, 0}, {0, d[1], 0}, {0, 0, d[2]}}}};
    }
    constexpr const Vec3& operator[](int row) const { return m[static_cast<std::size_t>(row)]; }
    constexpr Vec3& operator[](int row) { return m[static_cast<std::size_t>(row)]; }
};

constexpr Vec3 operator*(const Mat3& a, const Vec3& v) {
    return {a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
            a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
            a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2]};
}

constexpr Mat3 operator*(const Mat3& a, const Mat3& b) {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
    return r;
}

constexpr double determinant(const Mat3& a) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
           a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

// Inverse by the adjugate (Cramer's rule); the caller makes sure det ≠ 0 (colour matrices of
// non-degenerate primaries always are invertible).
constexpr Mat3 inverse(const Mat3& a) {
    const double inv_det = 1.0 / determinant(a);
    Mat3 r;
    r[0][0] = (a[1][1] * a[2][2] - a[1][2] * a[2][1]) * inv_det;
    r[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) * inv_det;
    r[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) * inv_det;
    r[1][0] = (a[1][2] * a[2][0] - a[1][0] * a[2][2]) * inv_det;
    r[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) * inv_det;
    r[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) * inv_det;
    r[2][0] = (a[1][0] * a[2][1] - a[1][1] * a[2][0]) * inv_det;
    r[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) * inv_det;
    r[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) * inv_det;
    return r;
}

// Largest absolute entry difference, for tests and documentation of matrix variants.
inline double max_abs_difference(const Mat3& a, const Mat3& b) {
    double d = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) d = std::fmax(d, std::fabs(a[i][j] - b[i][j]));
    return d;
}

}  // namespace imgtool::color
