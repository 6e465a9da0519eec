// The matrices of glTranslate, glRotate, glScale, glOrtho, glFrustum (OpenGL 2.1 §2.11.2),
// gluLookAt and gluPerspective (GLU 1.3 §4.1), a cofactor 4×4 inverse, the normal matrix
// (§2.11.3) and the matrix stack of §2.11.2. Matrices are row-major with column vectors.
#include "render/raster/transform.hpp"

#include <cmath>

namespace imgtool::render::raster {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool all_finite(std::initializer_list<double> values) {
    for (double v : values)
        if (!std::isfinite(v)) return false;
    return true;
}

// Hadamard's inequality |det A| ≤ Π‖row_i‖ makes |det| / Π‖row_i‖ a scale-free measure in
// [0, 1] (1 for orthogonal rows, 0 for singular ones); below this the matrix counts as singular.
// Comparing det with the entries' magnitude instead would call diag(1e-5, 1e5, 1, 1) singular.
constexpr double kSingularRatio = 1e-12;

bool is_regular(double det, const double* row_norms, int n) {
    double bound = 1;
    for (int i = 0; i < n; ++i) bound *= row_norms[i];
    return std::isfinite(det) && std::isfinite(bound) && bound > 0 &&
           std::abs(det) > kSingularRatio * bound;
}

}  // namespace

Mat4 translation_matrix(double x, double y, double z) { return Mat4::translate({x, y, z}); }

Mat4 scaling_matrix(double x, double y, double z) { return Mat4::scale({x, y, z}); }

// §2.11.2: with u = (x, y, z)/‖(x, y, z)‖, c = cos θ, s = sin θ and S the cross-product matrix
//   S = [0 −z y; z 0 −x; −y x 0],   R = u·uᵀ + c·(I − u·uᵀ) + s·S.
Mat4 rotation_matrix(double degrees, double x, double y, double z) {
    const double len = std::sqrt(x * x + y * y + z * z);
    Mat4 r;
    if (!(len > 0) || !std::isfinite(len) || !std::isfinite(degrees)) return r;
    x /= len;
    y /= len;
    z /= len;
    const double theta = degrees * (kPi / 180);
    const double c = std::cos(theta), s = std::sin(theta), t = 1 - c;
    // clang-format off
    r(0, 0) = x * x * t + c;     r(0, 1) = x * y * t - z * s; r(0, 2) = x * z * t + y * s;
    r(1, 0) = y * x * t + z * s; r(1, 1) = y * y * t + c;     r(1, 2) = y * z * t - x * s;
    r(2, 0) = z * x * t - y * s; r(2, 1) = z * y * t + x * s; r(2, 2) = z * z * t + c;
    // clang-format on
    return r;
}

// §2.11.2 glOrtho:
//   [2/(r−l)  0        0        −(r+l)/(r−l)]
//   [0        2/(t−b)  0        −(t+b)/(t−b)]
//   [0        0        −2/(f−n) −(f+n)/(f−n)]
//   [0        0        0        1           ]
// Non-finite arguments are refused too (they would fill the matrix with NaN).
bool ortho_matrix(double l, double r, double b, double t, double n, double f, Mat4& out) {
    if (!all_finite({l, r, b, t, n, f}) || l == r || b == t || n == f) return false;
    Mat4 m;
    m(0, 0) = 2 / (r - l);
    m(0, 3) = -(r + l) / (r - l);
    m(1, 1) = 2 / (t - b);
    m(1, 3) = -(t + b) / (t - b);
    m(2, 2) = -2 / (f - n);
    m(2, 3) = -(f + n) / (f - n);
    out = m;
    return true;
}

// §2.11.2 glFrustum:
//   [2n/(r−l)  0         (r+l)/(r−l)   0          ]
//   [0         2n/(t−b)  (t+b)/(t−b)   0          ]
//   [0         0         −(f+n)/(f−n)  −2fn/(f−n) ]
//   [0         0         −1            0          ]
bool frustum_matrix(double l, double r, double b, double t, double n, double f, Mat4& out) {
    if (!all_finite({l, r, b, t, n, f}) || n <= 0 || f <= 0 || l == r || b == t || n == f)
        return false;
    Mat4 m;
    m(0, 0) = 2 * n / (r - l);
    m(0, 2) = (r + l) / (r - l);
    m(1, 1) = 2 * n / (t - b);
    m(1, 2) = (t + b) / (t - b);
    m(2, 2) = -(f + n) / (f - n);
    m(2, 3) = -2 * f * n / (f - n);
    m(3, 2) = -1;
    m(3, 3) = 0;
    out = m;
    return true;
}

// GLU 1.3 §4.1 gluPerspective, with g = cot(fovy/2):
//   [g/aspect 0 0            0           ]
//   [0        g 0            0           ]
//   [0        0 (f+n)/(n−f)  2fn/(n−f)   ]
//   [0        0 −1           0           ]
// which is glFrustum(−t·aspect, t·aspect, −t, t, n, f) with t = n·tan(fovy/2). Invalid: what
// glFrustum refuses (n ≤ 0, f ≤ 0, n = f, aspect = 0 makes l = r) and fovy outside (0°, 180°),
// where tan(fovy/2) is 0, infinite or negative.
bool perspective_matrix(double fovy_deg, double aspect, double n, double f, Mat4& out) {
    if (!all_finite({fovy_deg, aspect, n, f}) || !(fovy_deg > 0 && fovy_deg < 180) || aspect == 0 ||
        n <= 0 || f <= 0 || n == f)
        return false;
    const double g = 1 / std::tan(fovy_deg * (kPi / 360));
    Mat4 m;
    m(0, 0) = g / aspect;
    m(1, 1) = g;
    m(2, 2) = (f + n) / (n - f);
    m(2, 3) = 2 * f * n / (n - f);
    m(3, 2) = -1;
    m(3, 3) = 0;
    out = m;
    return true;
}

// GLU 1.3 §4.1 gluLookAt: f = (center − eye)/‖·‖, s = f × up/‖·‖, u = s × f; the rows of
// the rotation are s, u, −f (the course's Aᵀ with A = (s, u, −f)) and the translation is
// −Aᵀ·eye, so eye ↦ origin and center ↦ the −z axis. s is normalised before u = s × f, as
// GLU's implementation does (the spec's text forgets it), so that u is a unit vector.
bool look_at_matrix(const Vec3& eye, const Vec3& center, const Vec3& up, Mat4& out) {
    if (!all_finite({eye.x, eye.y, eye.z, center.x, center.y, center.z, up.x, up.y, up.z}))
        return false;
    const Vec3 forward = center - eye;
    const double fl = length(forward), ul = length(up);
    if (!(fl > 0) || !(ul > 0)) return false;
    const Vec3 fn = forward / fl;
    const Vec3 side = cross(fn, up / ul);
    const double sl = length(side);  // sin of the angle between up and the view direction
    if (!(sl > 1e-12)) return false;
    const Vec3 s = side / sl;
    const Vec3 u = cross(s, fn);
    Mat4 m;
    const Vec3 rows[3] = {s, u, -fn};
    for (int r = 0; r < 3; ++r) {
        m(r, 0) = rows[r].x;
        m(r, 1) = rows[r].y;
        m(r, 2) = rows[r].z;
        m(r, 3) = -dot(rows[r], eye);
    }
    out = m;
    return true;
}

// A⁻¹ = adj(A)/det A with adj(A)_ij = (−1)^(i+j)·M_ji (M_ji: the minor without row j and
// column i). The 3×3 minors are expanded through the 2×2 determinants of rows 0–1 (s_k) and
// rows 2–3 (c_k), the Laplace expansion along the two row pairs; det A = Σ ±s_k·c_(5−k).
bool invert(const Mat4& a, Mat4& out) {
    const auto& m = a.m;
    const double s0 = m[0] * m[5] - m[4] * m[1];
    const double s1 = m[0] * m[6] - m[4] * m[2];
    const double s2 = m[0] * m[7] - m[4] * m[3];
    const double s3 = m[1] * m[6] - m[5] * m[2];
    const double s4 = m[1] * m[7] - m[5] * m[3];
    const double s5 = m[2] * m[7] - m[6] * m[3];
    const double c5 = m[10] * m[15] - m[14] * m[11];
    const double c4 = m[9] * m[15] - m[13] * m[11];
    const double c3 = m[9] * m[14] - m[13] * m[10];
    const double c2 = m[8] * m[15] - m[12] * m[11];
    const double c1 = m[8] * m[14] - m[12] * m[10];
    const double c0 = m[8] * m[13] - m[12] * m[9];
    const double det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;

    double norms[4];
    for (int r = 0; r < 4; ++r)
        norms[r] = std::sqrt(m[r * 4] * m[r * 4] + m[r * 4 + 1] * m[r * 4 + 1] +
                             m[r * 4 + 2] * m[r * 4 + 2] + m[r * 4 + 3] * m[r * 4 + 3]);
    if (!is_regular(det, norms, 4)) return false;
    const double id = 1 / det;

    Mat4 r;
    auto& o = r.m;
    o[0] = (m[5] * c5 - m[6] * c4 + m[7] * c3) * id;
    o[1] = (-m[1] * c5 + m[2] * c4 - m[3] * c3) * id;
    o[2] = (m[13] * s5 - m[14] * s4 + m[15] * s3) * id;
    o[3] = (-m[9] * s5 + m[10] * s4 - m[11] * s3) * id;
    o[4] = (-m[4] * c5 + m[6] * c2 - m[7] * c1) * id;
    o[5] = (m[0] * c5 - m[2] * c2 + m[3] * c1) * id;
    o[6] = (-m[12] * s5 + m[14] * s2 - m[15] * s1) * id;
    o[7] = (m[8] * s5 - m[10] * s2 + m[11] * s1) * id;
    o[8] = (m[4] * c4 - m[5] * c2 + m[7] * c0) * id;
    o[9] = (-m[0] * c4 + m[1] * c2 - m[3] * c0) * id;
    o[10] = (m[12] * s4 - m[13] * s2 + m[15] * s0) * id;
    o[11] = (-m[8] * s4 + m[9] * s2 - m[11] * s0) * id;
    o[12] = (-m[4] * c3 + m[5] * c1 - m[6] * c0) * id;
    o[13] = (m[0] * c3 - m[1] * c1 + m[2] * c0) * id;
    o[14] = (-m[12] * s3 + m[13] * s1 - m[14] * s0) * id;
    o[15] = (m[8] * s3 - m[9] * s1 + m[10] * s0) * id;
    out = r;
    return true;
}

// §2.11.3: normals transform by (M⁻¹)ᵀ of the upper-left 3×3 M. (M⁻¹)ᵀ = cof(M)/det M, the
// cofactor matrix itself (the adjugate is its transpose), so no transpose is needed.
bool normal_matrix(const Mat4& mv, Mat4& out) {
    const double det = mv.det3();
    double norms[3];
    for (int r = 0; r < 3; ++r)
        norms[r] = std::sqrt(mv(r, 0) * mv(r, 0) + mv(r, 1) * mv(r, 1) + mv(r, 2) * mv(r, 2));
    if (!is_regular(det, norms, 3)) return false;
    const double id = 1 / det;
    Mat4 n;  // identity outside the 3×3 block
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            // cofactor C_ij = (−1)^(i+j)·minor_ij; cyclic indices give the sign for free
            const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            n(i, j) = (mv(i1, j1) * mv(i2, j2) - mv(i1, j2) * mv(i2, j1)) * id;
        }
    out = n;
    return true;
}

MatrixStack::MatrixStack(int max_depth) : max_depth_(max_depth < 1 ? 1 : max_depth) {
    stack_.reserve(std::size_t(max_depth_));
    stack_.push_back(Mat4::identity());
}

void MatrixStack::multiply(const Mat4& m) { stack_.back() = stack_.back() * m; }

GlError MatrixStack::push() {
    if (int(stack_.size()) >= max_depth_) return GlError::stack_overflow;
    const Mat4 top_copy = stack_.back();  // not push_back(back()): no aliasing questions
    stack_.push_back(top_copy);
    return GlError::no_error;
}

GlError MatrixStack::pop() {
    if (stack_.size() <= 1) return GlError::stack_underflow;
    stack_.pop_back();
    return GlError::no_error;
}

}  // namespace imgtool::render::raster
