// The vertex-transform kernel: object positions (2, 3 or 4 floats, missing z = 0 and w = 1,
// §2.7) times a 4×4 float matrix, to clip coordinates — scalar, and AVX2+FMA picked at run time
// (simd.hpp). Both evaluate ((x·m0 + y·m1) + z·m2) + w·m3 with separate roundings, so their
// results are bit-identical (the tests compare whole pictures).
#pragma once

#include <cstdint>

#include "render/raster/vecf.hpp"

namespace imgtool::render::raster::detail {

struct Mat4f {
    float m[16];  // row-major
};
inline Vec4f mul(const Mat4f& a, const float p[4]) {
    return {a.m[0] * p[0] + a.m[1] * p[1] + a.m[2] * p[2] + a.m[3] * p[3],
            a.m[4] * p[0] + a.m[5] * p[1] + a.m[6] * p[2] + a.m[7] * p[3],
            a.m[8] * p[0] + a.m[9] * p[1] + a.m[10] * p[2] + a.m[11] * p[3],
            a.m[12] * p[0] + a.m[13] * p[1] + a.m[14] * p[2] + a.m[15] * p[3]};
}

// out[4·i ..] = M · position(first + i) for i < count; positions `size` floats every `stride`.
void transform_positions(const Mat4f& m, const float* positions, int size, int stride,
                         std::uint32_t first, std::uint32_t count, float* out, bool simd);
void transform_positions_scalar(const Mat4f& m, const float* positions, int size, int stride,
                                std::uint32_t first, std::uint32_t count, float* out);
void transform_positions_avx2(const Mat4f& m, const float* positions, int size, int stride,
                              std::uint32_t first, std::uint32_t count, float* out);

}  // namespace imgtool::render::raster::detail
