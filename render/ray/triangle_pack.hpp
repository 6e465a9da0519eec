// Leaves of four triangles tested at once (the "Triangle4" layout of Embree: Wald et al. 2014,
// "Embree: A Kernel Framework for Efficient CPU Ray Tracing", §4): a BVH leaf's triangles are
// stored lane by lane as float vertices, and one ray is intersected with all four by the
// watertight test of Woop, Benthin and Wald (JCGT 2(1), 2013, render/ray/triangle_test.hpp).
//
// The AVX2 path widens the floats to double and runs that test in four double lanes with the
// same operations in the same order as the scalar test (no FMA contraction: the function is
// compiled for AVX2 without FMA), so both find the same triangle at the same t, u, v, bit for
// bit, and the watertight guarantee of the scalar test carries over. The scalar twin loops
// over the lanes; tests compare the two. Padding lanes are masked out.
#pragma once

#include <cstdint>

#include "render/ray/triangle_test.hpp"
#include "render/scene/ray.hpp"

namespace imgtool::render {

struct alignas(16) TrianglePack {
    static constexpr int kLanes = 4;
    float p[3][3][kLanes];            // [vertex][axis][lane]
    std::uint32_t face[kLanes] = {};  // the lane's triangle (mesh face index)
};

// Nearest hit among the first `lanes` (1..4) triangles of the pack in (ray.tmin, best): returns
// the lane (lowest lane among equal t) and lowers best, setting hit.t, hit.u (weight of vertex
// 1) and hit.v (of vertex 2); -1 when none is hit.
inline int intersect_pack_scalar(const TrianglePack& pk, int lanes, const Ray& ray, const RayPre& pre, double& best,
                                 Hit& hit) {
    int found = -1;
    for (int l = 0; l < lanes; ++l) {
        const Vec3 v[3] = {{pk.p[0][0][l], pk.p[0][1][l], pk.p[0][2][l]},
                           {pk.p[1][0][l], pk.p[1][1][l], pk.p[1][2][l]},
                           {pk.p[2][0][l], pk.p[2][1][l], pk.p[2][2][l]}};
        if (intersect_triangle(v, ray, pre, best, hit)) found = l;
    }
    return found;
}

// The same in four AVX2 lanes (render/ray/triangle_pack_avx2.cpp); call only when
// pack_simd_available().
int intersect_pack_avx2(const TrianglePack& pk, int lanes, const Ray& ray, const RayPre& pre, double& best,
                        Hit& hit);
// Whether the CPU has AVX2 (detected once); IMGTOOL_RAY_SIMD=scalar in the environment turns
// the SIMD leaves off for the process (read once), for comparisons.
bool pack_simd_available();

}  // namespace imgtool::render
