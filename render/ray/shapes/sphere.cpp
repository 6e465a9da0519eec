// Ray–sphere: |V + a·r − C|² = R² is a quadratic in a.
#include <cmath>

#include "render/ray/shapes.hpp"

namespace imgtool::render {

bool solve_quadratic(double a, double b, double c, double& x0, double& x1) {
    if (a == 0) {
        if (b == 0) return false;
        x0 = x1 = -c / b;
        return true;
    }
    double disc = b * b - 4 * a * c;
    if (disc < 0) return false;
    double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    x0 = q / a;
    x1 = q != 0 ? c / q : x0;
    if (x0 > x1) std::swap(x0, x1);
    return true;
}

bool intersect(const Sphere& s, const Ray& ray, double& best, Hit& hit) {
    // With f = V − C: a = <r,r>, b = 2<r,f>, c = <f,f> − R². The discriminant is formed as
    // 4a(R² − |f − (<f,r>/a)·r|²), which does not lose precision when the sphere is far
    // away and small (Haines et al., Ray Tracing Gems ch. 7).
    Vec3 f = ray.origin - s.center;
    double a = dot(ray.dir, ray.dir);
    double b_half = dot(f, ray.dir);
    double c = dot(f, f) - s.radius * s.radius;
    Vec3 l = f - (b_half / a) * ray.dir;
    double disc = s.radius * s.radius - dot(l, l);
    if (disc < 0) return false;
    double q = -(b_half + std::copysign(std::sqrt(a * disc), b_half));
    double t0 = q / a, t1 = q != 0 ? c / q : t0;
    if (t0 > t1) std::swap(t0, t1);
    double t = t0 > ray.tmin ? t0 : t1;
    if (!(t > ray.tmin && t < best)) return false;
    best = t;
    hit.t = t;
    Vec3 n = (ray.at(t) - s.center) / s.radius;
    hit.geometric_normal = n;
    hit.material = s.material;
    return true;
}

}  // namespace imgtool::render
