// Private to render/scene: marching tetrahedra of a quadric over a sparse rectilinear grid
// (render/scene/tessellate_march.cpp), used by tessellate_quadric (tessellate_quadric.cpp, whose
// opening comment states the method and the error bound).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "render/scene/tessellate.hpp"

namespace imgtool::render::detail {

// F(c + d) = F(c) + ∇F(c)·d + ½ dᵀ𝐇d: the quadric expanded about c (d in local coordinates),
// 𝐇 = [[2A, D, F], [D, 2B, E], [F, E, 2C]] constant.
struct LocalQuadric {
    Vec3 c;         // expansion point (world)
    double f0 = 0;  // F(c)
    Vec3 g0;        // ∇F(c)
    double h[3][3]{};
    double h_norm = 0;  // ≥ the spectral norm of 𝐇: min(Frobenius norm, largest absolute row sum)

    double q(const Vec3& d) const {  // dᵀ𝐇d
        return h[0][0] * d.x * d.x + h[1][1] * d.y * d.y + h[2][2] * d.z * d.z +
               2 * (h[0][1] * d.x * d.y + h[1][2] * d.y * d.z + h[0][2] * d.x * d.z);
    }
    double value(const Vec3& d) const { return f0 + dot(g0, d) + 0.5 * q(d); }
    Vec3 gradient(const Vec3& d) const {
        return g0 + Vec3{h[0][0] * d.x + h[0][1] * d.y + h[0][2] * d.z, h[1][0] * d.x + h[1][1] * d.y + h[1][2] * d.z,
                         h[2][0] * d.x + h[2][1] * d.y + h[2][2] * d.z};
    }
};

// The ten coefficients q[0..9] (scene.hpp's order) expanded about c.
LocalQuadric expand(const double* q, const Vec3& c);

// A rectilinear grid: increasing vertex coordinates per axis, local to the quadric's c; the
// first and last are the domain's faces.
struct Grid {
    std::vector<double> x[3];
};

// The tolerance at a point (local coordinates): max_error, or, for a domain cut to the view,
// max_error · max(1, |P − eye| / d0): the same projected size beyond the distance d0.
struct Tolerance {
    double max_error = 0;
    bool graded = false;
    Vec3 eye;
    double d0 = 1;
    double at(const Vec3& p) const { return graded ? max_error * std::max(1.0, length(p - eye) / d0) : max_error; }
};

struct MarchResult {
    TriangleMesh mesh;
    double worst = 0;       // largest per-triangle error bound / tolerance (certified or sampled)
    bool aborted = false;   // stopped at `max_triangles`
};

// Marching tetrahedra over the grid cells the surface may cross (cells where an interval bound
// of F excludes a zero are skipped, recursively), at most `max_triangles` triangles.
MarchResult march(const LocalQuadric& f, const Grid& grid, const Tolerance& tol, int material,
                  std::size_t max_triangles);

}  // namespace imgtool::render::detail
