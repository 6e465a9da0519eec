// Ray–polygon as in the course: intersect the polygon's plane, project the hit point and the
// vertices onto the coordinate plane that drops the normal's largest component, and test the
// projected point with the crossing count of render/scene/polygon.hpp.
#include <cmath>
#include <vector>

#include "render/ray/shapes.hpp"
#include "render/scene/polygon.hpp"

namespace imgtool::render {

bool intersect(const Polygon& p, const Ray& ray, double& best, Hit& hit) {
    double denom = dot(p.normal, ray.dir);
    if (denom == 0) return false;
    double t = (p.d - dot(p.normal, ray.origin)) / denom;
    if (!(t > ray.tmin && t < best)) return false;
    Vec3 q = ray.at(t);
    const int ax = p.drop == 0 ? 1 : 0, ay = p.drop == 2 ? 1 : 2;
    // Small polygons (the common case) project onto the stack.
    double local[64];
    std::vector<double> heap;
    double* xy = local;
    const std::size_t n = p.vertices.size();
    if (2 * n > 64) {
        heap.resize(2 * n);
        xy = heap.data();
    }
    for (std::size_t i = 0; i < n; ++i) {
        xy[2 * i] = p.vertices[i][ax];
        xy[2 * i + 1] = p.vertices[i][ay];
    }
    if (!point_in_polygon({xy, 2 * n}, q[ax], q[ay])) return false;
    best = t;
    hit.t = t;
    hit.geometric_normal = p.normal;
    hit.material = p.material;
    return true;
}

}  // namespace imgtool::render
