// Four triangles against one ray in AVX2 double lanes (see triangle_pack.hpp). The function is
// compiled for AVX2 only (target attribute, no FMA), so every product and sum is rounded as in
// the scalar intersect_triangle and the lanes' results equal its results bit for bit.
#include <immintrin.h>

#include <cstdlib>
#include <cstring>

#include "render/ray/triangle_pack.hpp"

namespace imgtool::render {

bool pack_simd_available() {
#if defined(__x86_64__) || defined(__i386__)
    static const bool on = [] {
        const char* e = std::getenv("IMGTOOL_RAY_SIMD");
        if (e && std::strcmp(e, "scalar") == 0) return false;
        __builtin_cpu_init();
        return bool(__builtin_cpu_supports("avx2"));
    }();
    return on;
#else
    return false;
#endif
}

}  // namespace imgtool::render

#if defined(__x86_64__) || defined(__i386__)
// Everything below (lambdas included) is compiled for AVX2; the headers above are not (their
// inline functions must stay baseline code for the other translation units).
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif

namespace imgtool::render {

int intersect_pack_avx2(const TrianglePack& pk, int lanes, const Ray& ray,
                                                        const RayPre& pre, double& best, Hit& hit) {
    const int kx = pre.kx, ky = pre.ky, kz = pre.kz;
    auto load = [&](int vertex, int axis) { return _mm256_cvtps_pd(_mm_load_ps(pk.p[vertex][axis])); };
    const __m256d ox = _mm256_set1_pd(ray.origin[kx]), oy = _mm256_set1_pd(ray.origin[ky]),
                  oz = _mm256_set1_pd(ray.origin[kz]);
    const __m256d sx = _mm256_set1_pd(pre.sx), sy = _mm256_set1_pd(pre.sy), sz = _mm256_set1_pd(pre.sz);
    // Vertices relative to the ray origin (A = p0 − o, ...), components in the ray's axis order.
    const __m256d akx = _mm256_sub_pd(load(0, kx), ox), aky = _mm256_sub_pd(load(0, ky), oy),
                  akz = _mm256_sub_pd(load(0, kz), oz);
    const __m256d bkx = _mm256_sub_pd(load(1, kx), ox), bky = _mm256_sub_pd(load(1, ky), oy),
                  bkz = _mm256_sub_pd(load(1, kz), oz);
    const __m256d ckx = _mm256_sub_pd(load(2, kx), ox), cky = _mm256_sub_pd(load(2, ky), oy),
                  ckz = _mm256_sub_pd(load(2, kz), oz);
    // Shear (step 2): a_x = A_kx − S_x·A_kz, a_y = A_ky − S_y·A_kz.
    const __m256d ax = _mm256_sub_pd(akx, _mm256_mul_pd(sx, akz)), ay = _mm256_sub_pd(aky, _mm256_mul_pd(sy, akz));
    const __m256d bx = _mm256_sub_pd(bkx, _mm256_mul_pd(sx, bkz)), by = _mm256_sub_pd(bky, _mm256_mul_pd(sy, bkz));
    const __m256d cx = _mm256_sub_pd(ckx, _mm256_mul_pd(sx, ckz)), cy = _mm256_sub_pd(cky, _mm256_mul_pd(sy, ckz));
    // Edge functions U = c_x·b_y − c_y·b_x, V = a_x·c_y − a_y·c_x, W = b_x·a_y − b_y·a_x.
    const __m256d U = _mm256_sub_pd(_mm256_mul_pd(cx, by), _mm256_mul_pd(cy, bx));
    const __m256d V = _mm256_sub_pd(_mm256_mul_pd(ax, cy), _mm256_mul_pd(ay, cx));
    const __m256d W = _mm256_sub_pd(_mm256_mul_pd(bx, ay), _mm256_mul_pd(by, ax));
    const __m256d zero = _mm256_setzero_pd();
    const __m256d any_neg = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(U, zero, _CMP_LT_OQ), _mm256_cmp_pd(V, zero, _CMP_LT_OQ)),
                                         _mm256_cmp_pd(W, zero, _CMP_LT_OQ));
    const __m256d any_pos = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(U, zero, _CMP_GT_OQ), _mm256_cmp_pd(V, zero, _CMP_GT_OQ)),
                                         _mm256_cmp_pd(W, zero, _CMP_GT_OQ));
    const __m256d det = _mm256_add_pd(_mm256_add_pd(U, V), W);
    const __m256d az = _mm256_mul_pd(sz, akz), bz = _mm256_mul_pd(sz, bkz), cz = _mm256_mul_pd(sz, ckz);
    const __m256d T = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(U, az), _mm256_mul_pd(V, bz)), _mm256_mul_pd(W, cz));
    const __m256d inv = _mm256_div_pd(_mm256_set1_pd(1.0), det);
    const __m256d t = _mm256_mul_pd(T, inv);
    // Accepted: the signs agree, det ≠ 0 and tmin < t < best (NaN compares false, as in scalar).
    const __m256d ok = _mm256_andnot_pd(
        _mm256_or_pd(_mm256_and_pd(any_neg, any_pos), _mm256_cmp_pd(det, zero, _CMP_EQ_OQ)),
        _mm256_and_pd(_mm256_cmp_pd(t, _mm256_set1_pd(ray.tmin), _CMP_GT_OQ),
                      _mm256_cmp_pd(t, _mm256_set1_pd(best), _CMP_LT_OQ)));
    unsigned mask = unsigned(_mm256_movemask_pd(ok)) & ((1u << lanes) - 1);
    if (!mask) return -1;
    alignas(32) double ts[4];
    _mm256_store_pd(ts, t);
    // The nearest lane; the lowest among equal t (as the scalar loop, which needs t < best).
    int lane = __builtin_ctz(mask);
    for (unsigned m = mask & (mask - 1); m; m &= m - 1) {
        const int l = __builtin_ctz(m);
        if (ts[l] < ts[lane]) lane = l;
    }
    alignas(32) double vs[4], ws[4];
    _mm256_store_pd(vs, _mm256_mul_pd(V, inv));
    _mm256_store_pd(ws, _mm256_mul_pd(W, inv));
    best = ts[lane];
    hit.t = ts[lane];
    hit.u = vs[lane];
    hit.v = ws[lane];
    return lane;
}

}  // namespace imgtool::render

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

#else
namespace imgtool::render {
int intersect_pack_avx2(const TrianglePack& pk, int lanes, const Ray& ray, const RayPre& pre, double& best, Hit& hit) {
    return intersect_pack_scalar(pk, lanes, ray, pre, best, hit);
}
}  // namespace imgtool::render
#endif
