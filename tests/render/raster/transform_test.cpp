// The transformation matrices of OpenGL 2.1 §2.11.2 and GLU 1.3 §4.1 against matrices computed
// by hand, the course's composite example, the cofactor inverse, the normal matrix under a
// non-uniform scale and the matrix stack's overflow/underflow rules.
#include "render/raster/transform.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace imgtool::render::raster {
namespace {

const double kSqrt2 = std::sqrt(2.0), kSqrt3 = std::sqrt(3.0);

Mat4 rows(std::initializer_list<double> v) {
    Mat4 m;
    int i = 0;
    for (double x : v) m.m[std::size_t(i++)] = x;
    return m;
}

// P' = M·(x, y, z, 1) with the full 4×4 (the projections have a last row other than 0 0 0 1).
std::array<double, 4> apply(const Mat4& m, double x, double y, double z, double w = 1) {
    std::array<double, 4> r{};
    for (int i = 0; i < 4; ++i)
        r[std::size_t(i)] = m(i, 0) * x + m(i, 1) * y + m(i, 2) * z + m(i, 3) * w;
    return r;
}

void expect_matrix_near(const Mat4& got, const Mat4& want, double tol = 1e-12) {
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            EXPECT_NEAR(got(r, c), want(r, c), tol) << "entry (" << r << ", " << c << ")";
}

Mat4 sentinel() {
    Mat4 m;
    for (double& x : m.m) x = 42;
    return m;
}

TEST(Transform, TranslationAndScaling) {
    const Mat4 t = translation_matrix(1, -2, 3);
    expect_matrix_near(t, rows({1, 0, 0, 1, 0, 1, 0, -2, 0, 0, 1, 3, 0, 0, 0, 1}), 0);
    EXPECT_EQ(t.point({4, 5, 6}), Vec3(5, 3, 9));
    EXPECT_EQ(t.vector({4, 5, 6}), Vec3(4, 5, 6));  // directions ignore translations
    const Mat4 s = scaling_matrix(2, 3, -1);
    expect_matrix_near(s, rows({2, 0, 0, 0, 0, 3, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1}), 0);
    EXPECT_EQ(s.point({1, 1, 1}), Vec3(2, 3, -1));
}

TEST(Transform, RotationAboutTheCoordinateAxesIsCounterClockwise) {
    // Looking down the axis towards the origin, 90° turns x into y (about z), y into z (about
    // x) and z into x (about y).
    const Vec3 a = rotation_matrix(90, 0, 0, 1).point({1, 0, 0});
    EXPECT_NEAR(a.x, 0, 1e-15);
    EXPECT_NEAR(a.y, 1, 1e-15);
    EXPECT_NEAR(a.z, 0, 1e-15);
    const Vec3 b = rotation_matrix(90, 1, 0, 0).point({0, 1, 0});
    EXPECT_NEAR(b.x, 0, 1e-15);
    EXPECT_NEAR(b.y, 0, 1e-15);
    EXPECT_NEAR(b.z, 1, 1e-15);
    const Vec3 c = rotation_matrix(90, 0, 1, 0).point({0, 0, 1});
    EXPECT_NEAR(c.x, 1, 1e-15);
    EXPECT_NEAR(c.y, 0, 1e-15);
    EXPECT_NEAR(c.z, 0, 1e-15);
    // R_z(30°) by hand: [cos −sin; sin cos] = [√3/2 −1/2; 1/2 √3/2].
    expect_matrix_near(rotation_matrix(30, 0, 0, 1), rows({kSqrt3 / 2, -0.5, 0, 0, 0.5, kSqrt3 / 2,
                                                           0, 0, 0, 0, 1, 0, 0, 0, 0, 1}));
}

TEST(Transform, RotationAboutAGeneralAxisMatchesTheSpecFormula) {
    // 90° about (1, 1, 0): u = (1, 1, 0)/√2, c = 0, s = 1, so R = u·uᵀ + S with
    // u·uᵀ = [1/2 1/2 0; 1/2 1/2 0; 0 0 0] and S = [0 0 1/√2; 0 0 −1/√2; −1/√2 1/√2 0].
    const double h = 1 / kSqrt2;
    expect_matrix_near(rotation_matrix(90, 1, 1, 0),
                       rows({0.5, 0.5, h, 0, 0.5, 0.5, -h, 0, -h, h, 0, 0, 0, 0, 0, 1}));
    // 120° about (1, 1, 1) permutes the axes cyclically: c = −1/2, s = √3/2, u·uᵀ = 1/3 → the
    // matrix is exactly [0 0 1; 1 0 0; 0 1 0]. The axis is normalised first: (2, 2, 2) is the same.
    const Mat4 perm = rows({0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1});
    expect_matrix_near(rotation_matrix(120, 1, 1, 1), perm, 1e-15);
    expect_matrix_near(rotation_matrix(120, 2, 2, 2), perm, 1e-15);
    // A zero axis gives the identity.
    expect_matrix_near(rotation_matrix(77, 0, 0, 0), Mat4::identity(), 0);
}

TEST(Transform, OrthoEntriesAndCorners) {
    // glOrtho(0, 4, 1, 3, −1, 3): 2/(r−l) = 0.5, −(r+l)/(r−l) = −1, 2/(t−b) = 1,
    // −(t+b)/(t−b) = −2, −2/(f−n) = −0.5, −(f+n)/(f−n) = −0.5.
    Mat4 m;
    ASSERT_TRUE(ortho_matrix(0, 4, 1, 3, -1, 3, m));
    expect_matrix_near(m, rows({0.5, 0, 0, -1, 0, 1, 0, -2, 0, 0, -0.5, -0.5, 0, 0, 0, 1}), 0);
    // (l, b, −n) ↦ (−1, −1, −1) and (r, t, −f) ↦ (1, 1, 1).
    const auto lo = apply(m, 0, 1, 1), hi = apply(m, 4, 3, -3);
    EXPECT_EQ(lo, (std::array<double, 4>{-1, -1, -1, 1}));
    EXPECT_EQ(hi, (std::array<double, 4>{1, 1, 1, 1}));
}

TEST(Transform, FrustumEntriesAndCorners) {
    // glFrustum(−1, 3, −2, 2, 1, 5): 2n/(r−l) = 0.5, (r+l)/(r−l) = 0.5, 2n/(t−b) = 0.5,
    // (t+b)/(t−b) = 0, −(f+n)/(f−n) = −1.5, −2fn/(f−n) = −2.5.
    Mat4 m;
    ASSERT_TRUE(frustum_matrix(-1, 3, -2, 2, 1, 5, m));
    expect_matrix_near(m, rows({0.5, 0, 0.5, 0, 0, 0.5, 0, 0, 0, 0, -1.5, -2.5, 0, 0, -1, 0}), 0);
    // Near corner (l, b, −n) ↦ clip (−1, −1, −1, 1); far corner (r·f/n, t·f/n, −f) = (15, 10, −5)
    // ↦ clip (5, 5, 5, 5), NDC (1, 1, 1).
    EXPECT_EQ(apply(m, -1, -2, -1), (std::array<double, 4>{-1, -1, -1, 1}));
    EXPECT_EQ(apply(m, 15, 10, -5), (std::array<double, 4>{5, 5, 5, 5}));
}

TEST(Transform, PerspectiveIsTheSymmetricFrustum) {
    // gluPerspective(90°, 2, 1, 3): cot 45° = 1 → [0.5 0 0 0; 0 1 0 0; 0 0 −2 −3; 0 0 −1 0],
    // the same as glFrustum(−2, 2, −1, 1, 1, 3).
    Mat4 p, f;
    ASSERT_TRUE(perspective_matrix(90, 2, 1, 3, p));
    expect_matrix_near(p, rows({0.5, 0, 0, 0, 0, 1, 0, 0, 0, 0, -2, -3, 0, 0, -1, 0}), 1e-15);
    ASSERT_TRUE(frustum_matrix(-2, 2, -1, 1, 1, 3, f));
    expect_matrix_near(p, f, 1e-15);
    // gluPerspective(60°, 1, …): cot 30° = √3.
    ASSERT_TRUE(perspective_matrix(60, 1, 0.5, 10, p));
    EXPECT_NEAR(p(0, 0), kSqrt3, 1e-14);
    EXPECT_NEAR(p(1, 1), kSqrt3, 1e-14);
    EXPECT_NEAR(p(2, 2), -10.5 / 9.5, 1e-15);
    EXPECT_NEAR(p(2, 3), -10.0 / 9.5, 1e-15);
}

TEST(Transform, InvalidProjectionArgumentsReturnFalseAndLeaveTheOutputAlone) {
    const Mat4 s = sentinel();
    Mat4 m = s;
    EXPECT_FALSE(ortho_matrix(1, 1, 0, 1, 0, 1, m));  // l = r
    EXPECT_FALSE(ortho_matrix(0, 1, 2, 2, 0, 1, m));  // b = t
    EXPECT_FALSE(ortho_matrix(0, 1, 0, 1, 3, 3, m));  // n = f
    EXPECT_FALSE(ortho_matrix(0, NAN, 0, 1, 0, 1, m));
    EXPECT_FALSE(frustum_matrix(-1, 1, -1, 1, 0, 10, m));  // n ≤ 0
    EXPECT_FALSE(frustum_matrix(-1, 1, -1, 1, -1, 10, m));
    EXPECT_FALSE(frustum_matrix(-1, 1, -1, 1, 1, -10, m));  // f ≤ 0
    EXPECT_FALSE(frustum_matrix(-1, 1, -1, 1, 2, 2, m));    // n = f
    EXPECT_FALSE(frustum_matrix(1, 1, -1, 1, 1, 2, m));     // l = r
    EXPECT_FALSE(frustum_matrix(-1, 1, 3, 3, 1, 2, m));     // b = t
    EXPECT_FALSE(perspective_matrix(0, 1, 1, 2, m));
    EXPECT_FALSE(perspective_matrix(180, 1, 1, 2, m));
    EXPECT_FALSE(perspective_matrix(45, 0, 1, 2, m));
    EXPECT_FALSE(perspective_matrix(45, 1, 0, 2, m));
    EXPECT_FALSE(perspective_matrix(45, 1, 2, 2, m));
    EXPECT_FALSE(look_at_matrix({1, 2, 3}, {1, 2, 3}, {0, 1, 0}, m));   // eye = center
    EXPECT_FALSE(look_at_matrix({0, 0, 0}, {0, 5, 0}, {0, 1, 0}, m));   // up ∥ view direction
    EXPECT_FALSE(look_at_matrix({0, 0, 0}, {0, 0, -1}, {0, 0, 0}, m));  // zero up
    expect_matrix_near(m, s, 0);
}

TEST(Transform, LookAtMapsEyeToOriginAndCenterOntoMinusZ) {
    // eye (3, 0, 0) looking at the origin, up y: f = (−1, 0, 0), s = f × up = (0, 0, −1),
    // u = s × f = (0, 1, 0); rows s, u, −f and translation −(s·e, u·e, −f·e) = (0, 0, −3).
    Mat4 m;
    ASSERT_TRUE(look_at_matrix({3, 0, 0}, {0, 0, 0}, {0, 1, 0}, m));
    expect_matrix_near(m, rows({0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0, -3, 0, 0, 0, 1}));
    // eye (1, 2, 3), center (4, 6, 3) (distance 5), up z: f = (0.6, 0.8, 0), s = (0.8, −0.6, 0),
    // u = (0, 0, 1); translation (−s·e, −u·e, f·e) = (0.4, −3, 2.2).
    ASSERT_TRUE(look_at_matrix({1, 2, 3}, {4, 6, 3}, {0, 0, 1}, m));
    expect_matrix_near(m, rows({0.8, -0.6, 0, 0.4, 0, 0, 1, -3, -0.6, -0.8, 0, 2.2, 0, 0, 0, 1}),
                       1e-15);
    const Vec3 e = m.point({1, 2, 3}), c = m.point({4, 6, 3});
    EXPECT_NEAR(length(e), 0, 1e-15);
    EXPECT_NEAR(c.x, 0, 1e-15);
    EXPECT_NEAR(c.y, 0, 1e-15);
    EXPECT_NEAR(c.z, -5, 1e-15);
    // An up vector that is not perpendicular to the view is made so: u stays a unit vector in
    // the plane of up and f, and the rotation part is orthonormal with determinant 1.
    ASSERT_TRUE(look_at_matrix({0, 0, 0}, {0, 0, -2}, {1, 1, 0.5}, m));
    EXPECT_NEAR(m.det3(), 1, 1e-14);
    expect_matrix_near(m * m.transposed(), Mat4::identity(), 1e-14);
    const Vec3 up_eye = m.vector(normalize(Vec3{1, 1, 0.5}));
    EXPECT_NEAR(up_eye.x, 0, 1e-15);  // up lies in the eye's y–z plane, tilted towards +y
    EXPECT_GT(up_eye.y, 0);
}

TEST(Transform, CompositionDoesNotCommute) {
    // T(1, 0, 0)·R_z(90°) rotates first: (1, 0, 0) → (0, 1, 0) → (1, 1, 0);
    // R_z(90°)·T(1, 0, 0) translates first: (1, 0, 0) → (2, 0, 0) → (0, 2, 0).
    const Mat4 t = translation_matrix(1, 0, 0), r = rotation_matrix(90, 0, 0, 1);
    const Vec3 tr = (t * r).point({1, 0, 0}), rt = (r * t).point({1, 0, 0});
    EXPECT_NEAR(tr.x, 1, 1e-15);
    EXPECT_NEAR(tr.y, 1, 1e-15);
    EXPECT_NEAR(rt.x, 0, 1e-15);
    EXPECT_NEAR(rt.y, 2, 1e-15);
}

TEST(Transform, CoursesExampleThroughTheMatrixStack) {
    // P_WC = T(2,0,0)·R_z(−30°)·S(1,2,1)·P_MC for P_MC = (1, 1, 0):
    // S → (1, 2, 0); R_z(−30°) with cos = √3/2, sin = −1/2 →
    // (√3/2·1 + 1/2·2, −1/2·1 + √3/2·2, 0) = (√3/2 + 1, √3 − 1/2, 0); T → (3 + √3/2, √3 − 1/2, 0).
    MatrixStack stack(32);
    stack.load_identity();
    stack.multiply(translation_matrix(2, 0, 0));    // glTranslate(2, 0, 0)
    stack.multiply(rotation_matrix(-30, 0, 0, 1));  // glRotate(−30, 0, 0, 1)
    stack.multiply(scaling_matrix(1, 2, 1));        // glScale(1, 2, 1)
    const Vec3 p = stack.top().point({1, 1, 0});
    EXPECT_NEAR(p.x, 3 + kSqrt3 / 2, 1e-15);  // 3.8660254…
    EXPECT_NEAR(p.y, kSqrt3 - 0.5, 1e-15);    // 1.2320508…
    EXPECT_NEAR(p.z, 0, 1e-15);
}

TEST(Transform, InverseOfTheFrustumByHand) {
    // glFrustum's inverse in closed form: [(r−l)/2n 0 0 (r+l)/2n; 0 (t−b)/2n 0 (t+b)/2n;
    // 0 0 0 −1; 0 0 −(f−n)/2fn (f+n)/2fn] = [2 0 0 1; 0 2 0 0; 0 0 0 −1; 0 0 −0.4 0.6]
    // for (−1, 3, −2, 2, 1, 5).
    Mat4 m, inv;
    ASSERT_TRUE(frustum_matrix(-1, 3, -2, 2, 1, 5, m));
    ASSERT_TRUE(invert(m, inv));
    expect_matrix_near(inv, rows({2, 0, 0, 1, 0, 2, 0, 0, 0, 0, 0, -1, 0, 0, -0.4, 0.6}), 1e-15);
}

TEST(Transform, InverseTimesMatrixIsTheIdentity) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-3, 3);
    int inverted = 0;
    for (int k = 0; k < 200; ++k) {
        Mat4 m;
        for (double& x : m.m) x = u(rng);
        Mat4 inv;
        if (!invert(m, inv)) continue;
        ++inverted;
        expect_matrix_near(m * inv, Mat4::identity(), 1e-9);
        expect_matrix_near(inv * m, Mat4::identity(), 1e-9);
    }
    EXPECT_GT(inverted, 190);
    // Affine matrices agree with Mat4::inverse_affine.
    const Mat4 a =
        translation_matrix(1, 2, 3) * rotation_matrix(40, 1, -2, 3) * scaling_matrix(2, 0.5, 3);
    Mat4 inv;
    ASSERT_TRUE(invert(a, inv));
    expect_matrix_near(inv, a.inverse_affine(), 1e-14);
}

TEST(Transform, StressSingularMatricesAreRefusedButBadScalingIsNot) {
    const Mat4 s = sentinel();
    Mat4 out = s;
    EXPECT_FALSE(invert(scaling_matrix(1, 0, 1), out));
    // two equal rows
    EXPECT_FALSE(invert(rows({1, 2, 3, 4, 1, 2, 3, 4, 0, 1, 0, 0, 0, 0, 1, 1}), out));
    EXPECT_FALSE(
        invert(rows({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16}), out));  // rank 2
    Mat4 nan = Mat4::identity();
    nan(1, 2) = NAN;
    EXPECT_FALSE(invert(nan, out));
    expect_matrix_near(out, s, 0);
    // diag(1e−5, 1e5, 1, 1) has det 1: invertible whatever the entries' spread.
    ASSERT_TRUE(invert(scaling_matrix(1e-5, 1e5, 1), out));
    EXPECT_DOUBLE_EQ(out(0, 0), 1e5);
    EXPECT_DOUBLE_EQ(out(1, 1), 1e-5);
}

TEST(Transform, NormalMatrixKeepsNormalsPerpendicularUnderNonUniformScale) {
    // S(2, 1, 1): tangent t = (1, 1, 0), normal n = (1, −1, 0). M·t = (2, 1, 0); the normal
    // matrix diag(1/2, 1, 1) gives (1/2, −1, 0), perpendicular; M·n = (2, −1, 0) is not
    // (dot 3).
    const Mat4 m = scaling_matrix(2, 1, 1);
    Mat4 nm;
    ASSERT_TRUE(normal_matrix(m, nm));
    expect_matrix_near(nm, scaling_matrix(0.5, 1, 1), 1e-15);
    const Vec3 t = m.vector({1, 1, 0});
    EXPECT_DOUBLE_EQ(dot(nm.vector({1, -1, 0}), t), 0);
    EXPECT_DOUBLE_EQ(dot(m.vector({1, -1, 0}), t), 3);
    // Translations do not matter; S(2, 4, 1/2) → diag(1/2, 1/4, 2).
    ASSERT_TRUE(normal_matrix(translation_matrix(5, 6, 7) * scaling_matrix(2, 4, 0.5), nm));
    expect_matrix_near(nm, scaling_matrix(0.5, 0.25, 2), 1e-15);
    // A general modelview: every tangent of a surface stays perpendicular to its normal.
    const Mat4 mv = translation_matrix(1, -2, 0.5) * rotation_matrix(30, 0, 0, 1) *
                    scaling_matrix(2, 1, 3) * rotation_matrix(45, 1, 0, 0);
    ASSERT_TRUE(normal_matrix(mv, nm));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 100; ++k) {
        const Vec3 n{u(rng), u(rng), u(rng)}, a{u(rng), u(rng), u(rng)};
        const Vec3 tangent = cross(n, a);  // ⟂ n
        EXPECT_NEAR(dot(nm.vector(n), mv.vector(tangent)), 0, 1e-12);
    }
    // A flattening modelview has no normal matrix.
    EXPECT_FALSE(normal_matrix(scaling_matrix(1, 0, 1), nm));
}

TEST(MatrixStack, PushCopiesAndPopRestores) {
    MatrixStack s(4);
    EXPECT_EQ(s.depth(), 1);
    EXPECT_EQ(s.max_depth(), 4);
    expect_matrix_near(s.top(), Mat4::identity(), 0);
    s.multiply(translation_matrix(1, 0, 0));
    EXPECT_EQ(s.push(), GlError::no_error);
    EXPECT_EQ(s.depth(), 2);
    expect_matrix_near(s.top(), translation_matrix(1, 0, 0), 0);  // the copy
    s.multiply(scaling_matrix(2, 2, 2));                          // top = T·S
    EXPECT_EQ(s.top().point({1, 1, 1}), Vec3(3, 2, 2));
    EXPECT_EQ(s.pop(), GlError::no_error);
    expect_matrix_near(s.top(), translation_matrix(1, 0, 0), 0);
    s.load(scaling_matrix(3, 3, 3));
    expect_matrix_near(s.top(), scaling_matrix(3, 3, 3), 0);
    s.load_identity();
    expect_matrix_near(s.top(), Mat4::identity(), 0);
}

TEST(MatrixStack, OverflowAndUnderflowChangeNothing) {
    MatrixStack s(2);  // GL's minimum projection stack depth
    const Mat4 a = rotation_matrix(10, 0, 1, 0);
    s.load(a);
    EXPECT_EQ(s.push(), GlError::no_error);
    s.multiply(translation_matrix(0, 0, 5));
    const Mat4 top = s.top();
    EXPECT_EQ(s.push(), GlError::stack_overflow);
    EXPECT_EQ(s.depth(), 2);
    expect_matrix_near(s.top(), top, 0);
    EXPECT_EQ(s.pop(), GlError::no_error);
    expect_matrix_near(s.top(), a, 0);
    EXPECT_EQ(s.pop(), GlError::stack_underflow);
    EXPECT_EQ(s.depth(), 1);
    expect_matrix_near(s.top(), a, 0);
}

}  // namespace
}  // namespace imgtool::render::raster
