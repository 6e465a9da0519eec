// Ray–plane (<n, V + a·r> = <n, P0>) and ray–box (slab test with the entered face's normal).
#include <cmath>

#include "render/ray/shapes.hpp"

namespace imgtool::render {

bool intersect(const Plane& p, const Ray& ray, double& best, Hit& hit) {
    double denom = dot(p.normal, ray.dir);
    if (denom == 0) return false;  // parallel
    double t = dot(p.normal, p.point - ray.origin) / denom;
    if (!(t > ray.tmin && t < best)) return false;
    best = t;
    hit.t = t;
    hit.geometric_normal = p.normal;
    hit.material = p.material;
    return true;
}

bool intersect(const Box& b, const Ray& ray, const RayPre& pre, double& best, Hit& hit) {
    double tnear = -INFINITY, tfar = INFINITY;
    int near_axis = 0, far_axis = 0;
    for (int k = 0; k < 3; ++k) {
        double t0 = (b.box.lo[k] - ray.origin[k]) * pre.inv_dir[k];
        double t1 = (b.box.hi[k] - ray.origin[k]) * pre.inv_dir[k];
        if (t0 > t1) std::swap(t0, t1);
        if (std::isnan(t0)) continue;  // ray in the slab's boundary plane, parallel to it
        if (t0 > tnear) { tnear = t0; near_axis = k; }
        if (t1 < tfar) { tfar = t1; far_axis = k; }
    }
    if (tnear > tfar) return false;
    double t;
    int axis;
    if (tnear > ray.tmin) { t = tnear; axis = near_axis; }
    else if (tfar > ray.tmin) { t = tfar; axis = far_axis; }  // the ray starts inside
    else return false;
    if (!(t < best)) return false;
    best = t;
    hit.t = t;
    Vec3 n{0};
    Vec3 p = ray.at(t);
    n[axis] = std::abs(p[axis] - b.box.lo[axis]) < std::abs(p[axis] - b.box.hi[axis]) ? -1 : 1;
    hit.geometric_normal = n;
    hit.material = b.material;
    return true;
}

}  // namespace imgtool::render
