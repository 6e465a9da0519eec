// Ray–primitive intersection routines (render/ray/shapes/*.cpp), as in the course: substitute the
// ray R(a) = V + a·r into the surface equation F(P) = 0 and solve for a.
//
// Each `intersect` returns true when the primitive is hit at some a in (ray.tmin, best) and
// then lowers `best` to it; `hit` receives what the routine knows cheaply (normal for the
// analytic shapes, barycentrics for triangles); finish_hit (render/ray/intersect.hpp) completes it.
#pragma once

#include <span>

#include "render/scene/polygon.hpp"
#include "render/scene/ray.hpp"
#include "render/scene/scene.hpp"
#include "render/ray/triangle_test.hpp"

namespace imgtool::render {

// Roots of a·x² + b·x + c = 0 in ascending order, computed without cancellation
// (q = −(b + sign(b)·√disc)/2, x0 = q/a, x1 = c/q); false when there is no real root.
bool solve_quadratic(double a, double b, double c, double& x0, double& x1);

bool intersect(const Sphere& s, const Ray& ray, double& best, Hit& hit);
bool intersect(const Plane& p, const Ray& ray, double& best, Hit& hit);
bool intersect(const Box& b, const Ray& ray, const RayPre& pre, double& best, Hit& hit);
bool intersect(const Quadric& q, const Ray& ray, double& best, Hit& hit);
bool intersect(const Polygon& p, const Ray& ray, double& best, Hit& hit);
// Watertight ray/triangle test (Woop, Benthin, Wald 2013); hit.u, hit.v get barycentrics of
// p[1] and p[2].
bool intersect(const Triangle& t, const Ray& ray, const RayPre& pre, double& best, Hit& hit);
// intersect_triangle (render/ray/triangle_test.hpp) is the same test on three vertices alone.

// Point-in-polygon by the crossing test on 2-D points: a ray from (px, py) along +x crosses
// an odd number of edges exactly when the point is inside (even-odd rule; concave polygons
// work). Vertices exactly on the ray count as above it (the course's special case), so a
// crossing through a vertex is counted once.
bool point_in_polygon(std::span<const double> xy, double px, double py);

// Builds the derived fields of a polygon (normal by Newell's method, plane, dropped axis,
// bounds); false for degenerate polygons (fewer than 3 vertices, zero area, non-planar).
bool prepare_polygon(Polygon& p);

// Slab test: the entry/exit distances of the ray through the box, false when it misses
// within [tmin, tmax].
inline bool slab_test(const Aabb& b, const Ray& ray, const RayPre& pre, double tmax, double& t0) {
    double tx0 = (b.lo.x - ray.origin.x) * pre.inv_dir.x, tx1 = (b.hi.x - ray.origin.x) * pre.inv_dir.x;
    double ty0 = (b.lo.y - ray.origin.y) * pre.inv_dir.y, ty1 = (b.hi.y - ray.origin.y) * pre.inv_dir.y;
    double tz0 = (b.lo.z - ray.origin.z) * pre.inv_dir.z, tz1 = (b.hi.z - ray.origin.z) * pre.inv_dir.z;
    double lo = std::max({std::min(tx0, tx1), std::min(ty0, ty1), std::min(tz0, tz1), ray.tmin});
    double hi = std::min({std::max(tx0, tx1), std::max(ty0, ty1), std::max(tz0, tz1), tmax});
    // 1 + 2γ(3) scaling of the exit distance keeps the test conservative (Ize 2013).
    hi *= 1.0000000000000004;
    t0 = lo;
    return lo <= hi;
}

}  // namespace imgtool::render
