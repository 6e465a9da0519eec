// Vertex transform kernels (see detail/vertex_kernels.hpp).
#include <immintrin.h>

#include "render/raster/detail/vertex_kernels.hpp"
#include "render/raster/simd.hpp"

namespace imgtool::render::raster::detail {

void transform_positions_scalar(const Mat4f& m, const float* positions, int size, int stride,
                                std::uint32_t first, std::uint32_t count, float* out) {
    for (std::uint32_t i = 0; i < count; ++i) {
        const float* s = positions + std::size_t(first + i) * stride;
        const float p[4] = {s[0], size > 1 ? s[1] : 0.0f, size > 2 ? s[2] : 0.0f, size > 3 ? s[3] : 1.0f};
        const Vec4f r = mul(m, p);
        out[4 * i] = r.x;
        out[4 * i + 1] = r.y;
        out[4 * i + 2] = r.z;
        out[4 * i + 3] = r.w;
    }
}

// Two vertices per 256-bit register: the matrix columns broadcast into both halves, each
// vertex's x, y, z, w broadcast into its half; multiplies and adds in the scalar path's order
// (no fused multiply-add), so both paths give bit-identical clip coordinates.
__attribute__((target("avx2"))) void transform_positions_avx2(
    const Mat4f& m, const float* positions, int size, int stride, std::uint32_t first,
    std::uint32_t count, float* out) {
    if (size != 3 && size != 4) {
        transform_positions_scalar(m, positions, size, stride, first, count, out);
        return;
    }
    __m256 col[4];
    for (int c = 0; c < 4; ++c) {
        const __m128 v = _mm_setr_ps(m.m[c], m.m[4 + c], m.m[8 + c], m.m[12 + c]);
        col[c] = _mm256_set_m128(v, v);
    }
    const __m256 c0 = col[0], c1 = col[1], c2 = col[2], c3 = col[3];
    std::uint32_t i = 0;
    for (; i + 2 <= count; i += 2) {
        const float* a = positions + std::size_t(first + i) * stride;
        const float* b = a + stride;
        const __m256 x = _mm256_set_m128(_mm_set1_ps(b[0]), _mm_set1_ps(a[0]));
        const __m256 y = _mm256_set_m128(_mm_set1_ps(b[1]), _mm_set1_ps(a[1]));
        const __m256 z = _mm256_set_m128(_mm_set1_ps(b[2]), _mm_set1_ps(a[2]));
        // ((x·m0 + y·m1) + z·m2) + w·m3 with separate roundings, as the scalar expression.
        __m256 r = _mm256_add_ps(_mm256_mul_ps(x, c0), _mm256_mul_ps(y, c1));
        r = _mm256_add_ps(r, _mm256_mul_ps(z, c2));
        if (size == 4) {
            const __m256 w = _mm256_set_m128(_mm_set1_ps(b[3]), _mm_set1_ps(a[3]));
            r = _mm256_add_ps(r, _mm256_mul_ps(w, c3));
        } else {
            r = _mm256_add_ps(r, c3);
        }
        _mm256_storeu_ps(out + 4 * i, r);
    }
    if (i < count) transform_positions_scalar(m, positions, size, stride, first + i, count - i, out + 4 * i);
}

void transform_positions(const Mat4f& m, const float* positions, int size, int stride,
                         std::uint32_t first, std::uint32_t count, float* out, bool simd) {
    if (chosen_simd(simd) == SimdLevel::avx2)
        transform_positions_avx2(m, positions, size, stride, first, count, out);
    else
        transform_positions_scalar(m, positions, size, stride, first, count, out);
}

}  // namespace imgtool::render::raster::detail
