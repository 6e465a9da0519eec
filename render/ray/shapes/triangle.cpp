// The per-ray precomputation of the watertight triangle test (render/ray/triangle_test.hpp) and
// the test of a scene Triangle.
#include <cmath>

#include "render/ray/shapes.hpp"

namespace imgtool::render {

RayPre::RayPre(const Ray& r) {
    inv_dir = {1.0 / r.dir.x, 1.0 / r.dir.y, 1.0 / r.dir.z};
    neg[0] = inv_dir.x < 0;
    neg[1] = inv_dir.y < 0;
    neg[2] = inv_dir.z < 0;
    Vec3 a = vabs(r.dir);
    kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    if (r.dir[kz] < 0) std::swap(kx, ky);  // keep the winding direction
    sx = r.dir[kx] / r.dir[kz];
    sy = r.dir[ky] / r.dir[kz];
    sz = inv_dir[kz];  // = 1.0 / r.dir[kz], the same division
    for (int k = 0; k < 3; ++k) {
        of[k] = float(r.origin[k]);
        idf[k] = float(inv_dir[k]);
    }
    tminf = float(r.tmin);
}

bool intersect(const Triangle& tri, const Ray& ray, const RayPre& pre, double& best, Hit& hit) {
    if (!intersect_triangle(tri.p, ray, pre, best, hit)) return false;
    hit.material = tri.material;
    return true;
}

}  // namespace imgtool::render
