// Rays R(a) = V + a·r and the record of the nearest hit along one.
#pragma once

#include <cstdint>

#include "render/scene/vec.hpp"

namespace imgtool::render {

struct Ray {
    Vec3 origin;  // V
    Vec3 dir;     // r (not necessarily unit; distances are in units of |r|)
    double tmin = 0, tmax = INFINITY;
    Vec3 at(double a) const { return origin + dir * a; }
};

// Ray data precomputed once per ray for the slab test and the watertight triangle test.
struct RayPre {
    Vec3 inv_dir;
    int neg[3];
    // Woop et al. 2013: kz is the dimension of the largest |dir| component; kx, ky follow it
    // (swapped when dir[kz] < 0 to keep the winding); S shears the ray onto +z.
    int kx, ky, kz;
    double sx, sy, sz;
    // Float copies for the BVH's float slab test.
    float of[3], idf[3], tminf;
    RayPre() = default;
    explicit RayPre(const Ray& r);
};

struct Hit {
    double t = INFINITY;
    Vec3 point;
    Vec3 geometric_normal;  // unit, facing against the ray
    Vec3 normal;            // unit shading normal (interpolated on smooth meshes), same side
    double u = 0, v = 0;    // surface parameters for textures
    int material = -1;
    bool front_face = true;  // the ray arrived from the side the surface's outward normal faces
    std::uint32_t prim = 0;
    std::uint32_t slot = 0xffffffffu;  // BVH leaf position of a triangle hit (internal to the intersector)
};

}  // namespace imgtool::render
