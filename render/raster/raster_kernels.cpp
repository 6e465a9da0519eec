// Span kernels (see detail/raster_kernels.hpp).
#include <immintrin.h>

#include <vector>

#include "render/raster/detail/fragment.hpp"
#include "render/raster/detail/raster_kernels.hpp"
#include "render/raster/simd.hpp"

namespace imgtool::render::raster::detail {

namespace {
constexpr int kMaxRow = 16384;
constexpr std::int64_t kHalf = 128;  // pixel centre offset on the 1/256 grid
}  // namespace

std::uint32_t* span_hits_buffer() {
    thread_local std::vector<std::uint32_t> b(kMaxRow);
    return b.data();
}
float* span_depth_buffer() {
    thread_local std::vector<float> b(kMaxRow);
    return b.data();
}
float* span_lambda_buffer() {
    thread_local std::vector<float> b(2 * kMaxRow);
    return b.data();
}

int rasterize_span_scalar(const TriangleSpan& s, std::int64_t sy, const float* zrow,
                          std::uint32_t* hits, float* z, float* lambda, RasterStats& st) {
    const EdgeSetup& e = s.e;
    const std::int64_t sx = std::int64_t(s.px0) * 256 + kHalf;
    std::int64_t w0 = e.a[0] * sx + e.b[0] * sy + e.c[0];
    std::int64_t w1 = e.a[1] * sx + e.b[1] * sy + e.c[1];
    std::int64_t w2 = e.a[2] * sx + e.b[2] * sy + e.c[2];
    const std::int64_t s0 = e.a[0] * 256, s1 = e.a[1] * 256, s2 = e.a[2] * 256;
    int n = 0;
    std::uint64_t covered = 0, rejected = 0;
    for (int px = s.px0; px <= s.px1; ++px, w0 += s0, w1 += s1, w2 += s2) {
        if ((w0 + e.bias[0]) < 0 || (w1 + e.bias[1]) < 0 || (w2 + e.bias[2]) < 0) continue;
        ++covered;
        const float l1 = float(double(w1) * s.inv_area), l2 = float(double(w2) * s.inv_area);
        const float zz = s.z0 + l1 * s.dz1 + l2 * s.dz2;
        if (s.depth_test && !depth_passes(s.depth_func, zz, zrow[px])) {
            ++rejected;
            continue;
        }
        hits[n] = std::uint32_t(px);
        z[n] = zz;
        lambda[2 * n] = l1;
        lambda[2 * n + 1] = l2;
        ++n;
    }
    st.samples_covered += covered;
    st.fragments_depth_rejected += rejected;
    return n;
}

// AVX2 (no FMA target, so the compiler cannot fuse the float expressions and results stay
// identical to the scalar loop): four pixels per step. The edge values are exact 64-bit integers (the same as the
// scalar path); the inside test is a signed 64-bit compare; λ and z are computed per covered
// pixel with the same double/float operations as the scalar loop, so results are identical.
__attribute__((target("avx2"))) int rasterize_span_avx2(const TriangleSpan& s, std::int64_t sy,
                                                            const float* zrow, std::uint32_t* hits,
                                                            float* z, float* lambda, RasterStats& st) {
    const EdgeSetup& e = s.e;
    const std::int64_t sx = std::int64_t(s.px0) * 256 + kHalf;
    std::int64_t w0 = e.a[0] * sx + e.b[0] * sy + e.c[0] + e.bias[0];
    std::int64_t w1 = e.a[1] * sx + e.b[1] * sy + e.c[1] + e.bias[1];
    std::int64_t w2 = e.a[2] * sx + e.b[2] * sy + e.c[2] + e.bias[2];
    const std::int64_t s0 = e.a[0] * 256, s1 = e.a[1] * 256, s2 = e.a[2] * 256;
    __m256i v0 = _mm256_setr_epi64x(w0, w0 + s0, w0 + 2 * s0, w0 + 3 * s0);
    __m256i v1 = _mm256_setr_epi64x(w1, w1 + s1, w1 + 2 * s1, w1 + 3 * s1);
    __m256i v2 = _mm256_setr_epi64x(w2, w2 + s2, w2 + 2 * s2, w2 + 3 * s2);
    const __m256i d0 = _mm256_set1_epi64x(4 * s0), d1 = _mm256_set1_epi64x(4 * s1), d2 = _mm256_set1_epi64x(4 * s2);
    const __m256i neg = _mm256_set1_epi64x(-1);
    int n = 0;
    std::uint64_t covered = 0, rejected = 0;
    for (int px = s.px0; px <= s.px1; px += 4) {
        // inside ⇔ w ≥ 0 ⇔ w > −1
        const __m256i in = _mm256_and_si256(_mm256_and_si256(_mm256_cmpgt_epi64(v0, neg), _mm256_cmpgt_epi64(v1, neg)),
                                            _mm256_cmpgt_epi64(v2, neg));
        int mask = _mm256_movemask_pd(_mm256_castsi256_pd(in));
        const int left = s.px1 - px + 1;
        if (left < 4) mask &= (1 << left) - 1;
        if (mask) {
            alignas(32) std::int64_t b1[4], b2[4];
            _mm256_store_si256(reinterpret_cast<__m256i*>(b1), v1);
            _mm256_store_si256(reinterpret_cast<__m256i*>(b2), v2);
            while (mask) {
                const int k = __builtin_ctz(unsigned(mask));
                mask &= mask - 1;
                ++covered;
                const int x = px + k;
                const float l1 = float(double(b1[k] - e.bias[1]) * s.inv_area);
                const float l2 = float(double(b2[k] - e.bias[2]) * s.inv_area);
                const float zz = s.z0 + l1 * s.dz1 + l2 * s.dz2;
                if (s.depth_test && !depth_passes(s.depth_func, zz, zrow[x])) {
                    ++rejected;
                    continue;
                }
                hits[n] = std::uint32_t(x);
                z[n] = zz;
                lambda[2 * n] = l1;
                lambda[2 * n + 1] = l2;
                ++n;
            }
        }
        v0 = _mm256_add_epi64(v0, d0);
        v1 = _mm256_add_epi64(v1, d1);
        v2 = _mm256_add_epi64(v2, d2);
    }
    st.samples_covered += covered;
    st.fragments_depth_rejected += rejected;
    return n;
}

void setup_varyings(const float* v0, const float* v1, const float* v2, int n, VaryingSetup& s) {
    s.blocks = (n + 7) / 8;
    const int padded = s.blocks * 8;
    for (int k = 0; k < n; ++k) {
        s.a0[k] = v0[k];
        s.d1[k] = v1[k] - v0[k];
        s.d2[k] = v2[k] - v0[k];
    }
    for (int k = n; k < padded; ++k) s.a0[k] = s.d1[k] = s.d2[k] = 0;
}

namespace {
void interpolate_scalar(const VaryingSetup& s, float b, float c, float* out) {
    for (int k = 0; k < s.blocks * 8; ++k) out[k] = (s.a0[k] + b * s.d1[k]) + c * s.d2[k];
}

__attribute__((target("avx2"))) void interpolate_avx2(const VaryingSetup& s, float b, float c, float* out) {
    const __m256 vb = _mm256_set1_ps(b), vc = _mm256_set1_ps(c);
    for (int k = 0; k < s.blocks * 8; k += 8) {
        const __m256 r = _mm256_add_ps(_mm256_add_ps(_mm256_load_ps(s.a0 + k), _mm256_mul_ps(vb, _mm256_load_ps(s.d1 + k))),
                                       _mm256_mul_ps(vc, _mm256_load_ps(s.d2 + k)));
        _mm256_storeu_ps(out + k, r);
    }
}
}  // namespace

void interpolate_varyings(const VaryingSetup& s, float b, float c, float* out, bool avx2) {
    if (avx2) interpolate_avx2(s, b, c, out);
    else interpolate_scalar(s, b, c, out);
}

int rasterize_span(const TriangleSpan& s, std::int64_t sy, const float* zrow, std::uint32_t* hits,
                   float* z, float* lambda, RasterStats& st, bool simd) {
    // Short spans (most triangles of a dense mesh) are not worth the vector setup.
    if (s.px1 - s.px0 >= 7 && chosen_simd(simd) == SimdLevel::avx2)
        return rasterize_span_avx2(s, sy, zrow, hits, z, lambda, st);
    return rasterize_span_scalar(s, sy, zrow, hits, z, lambda, st);
}

}  // namespace imgtool::render::raster::detail
