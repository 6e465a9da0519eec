// Polygon geometry shared by both renderers (see polygon.hpp): the crossing test and the plane,
// bounds and projection axis of a scene polygon.
#include "render/scene/polygon.hpp"

#include <cmath>

namespace imgtool::render {

bool point_in_polygon(std::span<const double> xy, double px, double py) {
    const std::size_t n = xy.size() / 2;
    bool inside = false;
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        // Edge from vertex j to vertex i, translated so the test point is the origin.
        double x0 = xy[2 * j] - px, y0 = xy[2 * j + 1] - py;
        double x1 = xy[2 * i] - px, y1 = xy[2 * i + 1] - py;
        // Special case of the course: a vertex on the x-axis (y = 0) counts as above it, so
        // an edge touching the axis at a vertex is counted by exactly one of its two edges.
        bool a0 = y0 >= 0, a1 = y1 >= 0;
        if (a0 == a1) continue;             // trivial reject: both endpoints on one side
        if (x0 < 0 && x1 < 0) continue;     // trivial reject: both left of the origin
        if (x0 >= 0 && x1 >= 0) {           // trivial accept: both right, y changes sign
            inside = !inside;
            continue;
        }
        // The edge straddles the y-axis: where does it cross y = 0?
        double xc = x0 - y0 * (x1 - x0) / (y1 - y0);
        if (xc >= 0) inside = !inside;
    }
    return inside;
}

bool prepare_polygon(Polygon& p) {
    const std::size_t n = p.vertices.size();
    if (n < 3) return false;
    // Newell's method: robust normal of a (possibly concave) planar polygon.
    Vec3 nrm{0};
    Vec3 centroid{0};
    p.bounds = Aabb{};
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& a = p.vertices[i];
        const Vec3& b = p.vertices[(i + 1) % n];
        nrm.x += (a.y - b.y) * (a.z + b.z);
        nrm.y += (a.z - b.z) * (a.x + b.x);
        nrm.z += (a.x - b.x) * (a.y + b.y);
        centroid += a;
        p.bounds.extend(a);
    }
    double len = length(nrm);
    double size = length(p.bounds.extent());
    if (!(len > 1e-12 * size * size) || !std::isfinite(len)) return false;  // zero area
    p.normal = nrm / len;
    centroid = centroid / double(n);
    p.d = dot(p.normal, centroid);
    for (const Vec3& v : p.vertices) {
        if (std::abs(dot(p.normal, v) - p.d) > 1e-6 * size) return false;  // not planar
    }
    Vec3 an = vabs(p.normal);
    p.drop = an.x > an.y ? (an.x > an.z ? 0 : 2) : (an.y > an.z ? 1 : 2);
    return true;
}

}  // namespace imgtool::render
