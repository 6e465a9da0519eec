// Matrix stacks and the matrices of the OpenGL 1.x transformation calls: glTranslate, glRotate,
// glScale, glOrtho, glFrustum (OpenGL 2.1 specification §2.11.2), gluLookAt and gluPerspective
// (GLU 1.3 §4.1). Matrices are render::Mat4 (row-major, column vectors: P' = M·P), composed as
// GL does: every call multiplies the top of the stack on the right, C' = C·M, so the call issued
// last applies to the vertex first. The course's example P_WC = T(2,0,0)·R_z(−30°)·S(1,2,1)·P_MC
// is translate(2,0,0); rotate(−30, 0,0,1); scale(1,2,1).
#pragma once

#include <vector>

#include "render/raster/gl_types.hpp"
#include "render/scene/vec.hpp"

namespace imgtool::render::raster {

Mat4 translation_matrix(double x, double y, double z);
// §2.11.2: rotation by `degrees` counter-clockwise about the axis (x, y, z), normalised first;
// a zero axis gives the identity.
Mat4 rotation_matrix(double degrees, double x, double y, double z);
Mat4 scaling_matrix(double x, double y, double z);
// glOrtho / glFrustum; invalid arguments (l = r, b = t, n = f; frustum n ≤ 0 or f ≤ 0) return
// false and leave `out` alone (GL's INVALID_VALUE).
bool ortho_matrix(double l, double r, double b, double t, double n, double f, Mat4& out);
bool frustum_matrix(double l, double r, double b, double t, double n, double f, Mat4& out);
// gluPerspective(fovy in degrees, aspect, zNear, zFar): frustum with t = n·tan(fovy/2).
bool perspective_matrix(double fovy_deg, double aspect, double n, double f, Mat4& out);
// gluLookAt: the viewing transform T_V = [Aᵀ, −Aᵀ·V] of the course, with A = (s, u, −f).
// Degenerate input (eye = center, up parallel to the view direction) returns false.
bool look_at_matrix(const Vec3& eye, const Vec3& center, const Vec3& up, Mat4& out);

// General 4×4 inverse by cofactors; false when singular (|det| tiny relative to the entries).
bool invert(const Mat4& m, Mat4& out);
// The normal matrix of §2.11.3: the inverse transpose of the upper-left 3×3 of the modelview
// (returned in the upper-left 3×3 of a Mat4); false when that block is singular.
bool normal_matrix(const Mat4& modelview, Mat4& out);

// A matrix stack of fixed depth (GL: at least 32 for modelview, 2 for projection and texture).
// push copies the top; push on a full stack and pop on a one-entry stack fail with
// stack_overflow / stack_underflow and change nothing (§2.11.2).
class MatrixStack {
public:
    explicit MatrixStack(int max_depth);
    const Mat4& top() const { return stack_.back(); }
    void load(const Mat4& m) { stack_.back() = m; }
    void load_identity() { stack_.back() = Mat4::identity(); }
    void multiply(const Mat4& m);  // top = top · m
    GlError push();
    GlError pop();
    int depth() const { return int(stack_.size()); }
    int max_depth() const { return max_depth_; }

private:
    std::vector<Mat4> stack_;
    int max_depth_;
};

}  // namespace imgtool::render::raster
