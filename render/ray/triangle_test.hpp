// Watertight ray/triangle intersection (S. Woop, C. Benthin, I. Wald, "Watertight Ray/Triangle
// Intersection", JCGT 2(1), 2013): the vertices are translated to the ray origin, permuted so
// the ray's dominant axis is z and sheared so the ray is +z; the 2-D edge functions U, V, W
// then decide coverage exactly on shared edges (both neighbours see the same U/V/W values
// with opposite signs), so no ray slips through between two triangles.
// Inline, because BVH leaves call it for every candidate triangle.
#pragma once

#include "render/scene/ray.hpp"

namespace imgtool::render {

// Tests the triangle p[0..2]; on a hit nearer than best, lowers best and sets hit.t and the
// barycentric weights hit.u (of p[1]) and hit.v (of p[2]).
inline bool intersect_triangle(const Vec3* p, const Ray& ray, const RayPre& pre, double& best, Hit& hit) {
    const Vec3 A = p[0] - ray.origin, B = p[1] - ray.origin, C = p[2] - ray.origin;
    // Shear and scale of the vertices (step 2 of the algorithm).
    const double ax = A[pre.kx] - pre.sx * A[pre.kz], ay = A[pre.ky] - pre.sy * A[pre.kz];
    const double bx = B[pre.kx] - pre.sx * B[pre.kz], by = B[pre.ky] - pre.sy * B[pre.kz];
    const double cx = C[pre.kx] - pre.sx * C[pre.kz], cy = C[pre.ky] - pre.sy * C[pre.kz];
    // Scaled barycentric coordinates (2-D edge functions).
    double U = cx * by - cy * bx;
    double V = ax * cy - ay * cx;
    double W = bx * ay - by * ax;
    if ((U < 0 || V < 0 || W < 0) && (U > 0 || V > 0 || W > 0)) return false;
    const double det = U + V + W;
    if (det == 0) return false;  // the ray lies in the triangle's plane (or degenerate)
    const double az = pre.sz * A[pre.kz], bz = pre.sz * B[pre.kz], cz = pre.sz * C[pre.kz];
    const double T = U * az + V * bz + W * cz;
    // Compare T against tmin·det and best·det with det's sign, avoiding the division.
    const double inv = 1.0 / det;
    const double t = T * inv;
    if (!(t > ray.tmin && t < best)) return false;
    best = t;
    hit.t = t;
    hit.u = V * inv;  // weight of p[1]
    hit.v = W * inv;  // weight of p[2]
    return true;
}

}  // namespace imgtool::render
