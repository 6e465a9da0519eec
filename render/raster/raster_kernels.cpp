// Span kernels (see detail/raster_kernels.hpp).
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/raster/detail/fragment.hpp"
#include "render/raster/detail/raster_kernels.hpp"
#include "render/raster/simd.hpp"

namespace imgtool::render::raster::detail {

namespace {
constexpr int kMaxRow = kSpanLambda2;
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
        lambda[n] = l1;
        lambda[kSpanLambda2 + n] = l2;
        ++n;
    }
    st.samples_covered += covered;
    st.fragments_depth_rejected += rejected;
    return n;
}

// AVX2 (no FMA target, so the compiler cannot fuse the float expressions and results stay
// identical to the scalar loop): four pixels per step. The edge values are exact 64-bit integers
// (the same as the scalar path); the inside test is a signed 64-bit compare. λ = double(w)·(1/area)
// is formed four at a time: an integer |w| < 2^51 becomes a double exactly by adding it to the bit
// pattern of 2^52 + 2^51 and subtracting that number (spans whose edge values could be larger use
// the scalar loop); then the same double multiply, the same rounding to float and the same float
// z = (z0 + λ1·dz1) + λ2·dz2 as the scalar loop, and the depth test as a vector compare.
namespace {

__attribute__((target("avx2"))) inline __m256d exact_double(__m256i x) {
    const __m256i magic_bits = _mm256_set1_epi64x(0x4338000000000000LL);  // 2^52 + 2^51
    return _mm256_sub_pd(_mm256_castsi256_pd(_mm256_add_epi64(x, magic_bits)),
                         _mm256_castsi256_pd(magic_bits));
}

__attribute__((target("avx2"))) inline __m128 depth_compare(CompareFunc f, __m128 z, __m128 stored) {
    switch (f) {
        case CompareFunc::never: return _mm_setzero_ps();
        case CompareFunc::less: return _mm_cmp_ps(z, stored, _CMP_LT_OQ);
        case CompareFunc::equal: return _mm_cmp_ps(z, stored, _CMP_EQ_OQ);
        case CompareFunc::lequal: return _mm_cmp_ps(z, stored, _CMP_LE_OQ);
        case CompareFunc::greater: return _mm_cmp_ps(z, stored, _CMP_GT_OQ);
        case CompareFunc::notequal: return _mm_cmp_ps(z, stored, _CMP_NEQ_UQ);
        case CompareFunc::gequal: return _mm_cmp_ps(z, stored, _CMP_GE_OQ);
        case CompareFunc::always: break;
    }
    return _mm_castsi128_ps(_mm_set1_epi32(-1));
}

}  // namespace

__attribute__((target("avx2"))) int rasterize_span_avx2(const TriangleSpan& s, std::int64_t sy,
                                                            const float* zrow, std::uint32_t* hits,
                                                            float* z, float* lambda, RasterStats& st) {
    const EdgeSetup& e = s.e;
    const std::int64_t sx = std::int64_t(s.px0) * 256 + kHalf;
    // Without bias: the λ numerators; the inside test adds the bias.
    std::int64_t w0 = e.a[0] * sx + e.b[0] * sy + e.c[0];
    std::int64_t w1 = e.a[1] * sx + e.b[1] * sy + e.c[1];
    std::int64_t w2 = e.a[2] * sx + e.b[2] * sy + e.c[2];
    const std::int64_t s0 = e.a[0] * 256, s1 = e.a[1] * 256, s2 = e.a[2] * 256;
    const std::int64_t steps = (s.px1 - s.px0) / 4 * 4 + 3;  // the last lane's offset
    constexpr std::int64_t kExact = std::int64_t(1) << 51;
    auto small = [&](std::int64_t w, std::int64_t d) {
        const std::int64_t last = w + steps * d;
        return w > -kExact && w < kExact && last > -kExact && last < kExact;
    };
    if (!small(w1, s1) || !small(w2, s2)) return rasterize_span_scalar(s, sy, zrow, hits, z, lambda, st);
    __m256i v0 = _mm256_setr_epi64x(w0, w0 + s0, w0 + 2 * s0, w0 + 3 * s0);
    __m256i v1 = _mm256_setr_epi64x(w1, w1 + s1, w1 + 2 * s1, w1 + 3 * s1);
    __m256i v2 = _mm256_setr_epi64x(w2, w2 + s2, w2 + 2 * s2, w2 + 3 * s2);
    const __m256i d0 = _mm256_set1_epi64x(4 * s0), d1 = _mm256_set1_epi64x(4 * s1), d2 = _mm256_set1_epi64x(4 * s2);
    // inside ⇔ w + bias ≥ 0 ⇔ w > −1 − bias
    const __m256i lim0 = _mm256_set1_epi64x(-1 - e.bias[0]), lim1 = _mm256_set1_epi64x(-1 - e.bias[1]),
                  lim2 = _mm256_set1_epi64x(-1 - e.bias[2]);
    const __m256d inv_area = _mm256_set1_pd(s.inv_area);
    const __m128 z0 = _mm_set1_ps(s.z0), dz1 = _mm_set1_ps(s.dz1), dz2 = _mm_set1_ps(s.dz2);
    int n = 0;
    std::uint64_t covered = 0, rejected = 0;
    for (int px = s.px0; px <= s.px1; px += 4) {
        const __m256i in = _mm256_and_si256(_mm256_and_si256(_mm256_cmpgt_epi64(v0, lim0), _mm256_cmpgt_epi64(v1, lim1)),
                                            _mm256_cmpgt_epi64(v2, lim2));
        int mask = _mm256_movemask_pd(_mm256_castsi256_pd(in));
        const int left = s.px1 - px + 1;
        if (left < 4) mask &= (1 << left) - 1;
        if (mask) {
            const __m128 l1 = _mm256_cvtpd_ps(_mm256_mul_pd(exact_double(v1), inv_area));
            const __m128 l2 = _mm256_cvtpd_ps(_mm256_mul_pd(exact_double(v2), inv_area));
            const __m128 zz = _mm_add_ps(_mm_add_ps(z0, _mm_mul_ps(l1, dz1)), _mm_mul_ps(l2, dz2));
            covered += unsigned(__builtin_popcount(unsigned(mask)));
            if (s.depth_test) {
                __m128 stored;
                if (left >= 4) {
                    stored = _mm_loadu_ps(zrow + px);
                } else {
                    alignas(16) float tail[4] = {0, 0, 0, 0};
                    for (int k = 0; k < left; ++k) tail[k] = zrow[px + k];
                    stored = _mm_load_ps(tail);
                }
                const int pass = mask & _mm_movemask_ps(depth_compare(s.depth_func, zz, stored));
                rejected += unsigned(__builtin_popcount(unsigned(mask & ~pass)));
                mask = pass;
            }
            if (mask == 0xF) {  // the inside of a span: four fragments in a row
                _mm_storeu_si128(reinterpret_cast<__m128i*>(hits + n), _mm_add_epi32(_mm_set1_epi32(px), _mm_setr_epi32(0, 1, 2, 3)));
                _mm_storeu_ps(z + n, zz);
                _mm_storeu_ps(lambda + n, l1);
                _mm_storeu_ps(lambda + kSpanLambda2 + n, l2);
                n += 4;
                mask = 0;
            }
            alignas(16) float a1[4], a2[4], az[4];
            _mm_store_ps(a1, l1);
            _mm_store_ps(a2, l2);
            _mm_store_ps(az, zz);
            while (mask) {
                const int k = __builtin_ctz(unsigned(mask));
                mask &= mask - 1;
                hits[n] = std::uint32_t(px + k);
                z[n] = az[k];
                lambda[n] = a1[k];
                lambda[kSpanLambda2 + n] = a2[k];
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

// The columns of row sy where every edge function can be ≥ 0, from each edge's crossing of the
// row (E is linear in x), widened by a pixel on both sides so that rounding never drops a pixel:
// the kernels still test every column they are given, exactly, so only empty columns go.
bool narrow_span(const TriangleSpan& s, std::int64_t sy, int& px0, int& px1) {
    double lo = px0, hi = px1;
    for (int i = 0; i < 3; ++i) {
        const std::int64_t a = s.e.a[i];
        // E(px) = a·(256·px + 128) + r, r = b·sy + c + bias
        const double r = double(s.e.b[i]) * double(sy) + double(s.e.c[i]) + double(s.e.bias[i]);
        if (a == 0) {
            if (r < 0) return false;  // this row lies outside the edge
            continue;
        }
        const double x = (-r / double(a) - 128.0) / 256.0;  // E(x) = 0
        if (a > 0) lo = std::max(lo, std::floor(x) - 1);
        else hi = std::min(hi, std::ceil(x) + 1);
    }
    if (lo > hi) return false;
    px0 = int(lo);
    px1 = int(hi);
    return true;
}

int rasterize_span(const TriangleSpan& span, std::int64_t sy, const float* zrow, std::uint32_t* hits,
                   float* z, float* lambda, RasterStats& st, bool simd) {
    TriangleSpan s = span;
    if (!narrow_span(span, sy, s.px0, s.px1)) return 0;
    // Short spans (most triangles of a dense mesh) are not worth the vector setup.
    if (s.px1 - s.px0 >= 7 && chosen_simd(simd) == SimdLevel::avx2)
        return rasterize_span_avx2(s, sy, zrow, hits, z, lambda, st);
    return rasterize_span_scalar(s, sy, zrow, hits, z, lambda, st);
}

}  // namespace imgtool::render::raster::detail
