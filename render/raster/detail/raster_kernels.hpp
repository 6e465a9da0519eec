// The span kernel of triangle rasterization (private to render/raster): for one row of pixel
// centres, the coverage by the three edge functions with the top-left rule, the window depth
// interpolated from the barycentrics, and the early depth test against the depth buffer —
// scalar, and AVX2 (4 pixels per step in 64-bit lanes) picked at run time. Both produce the
// same hits, depths and barycentrics bit for bit (the same integer edge values and the same
// float operations in the same order), which the tests check.
#pragma once

#include <cstdint>

#include "render/raster/clip.hpp"
#include "render/raster/gl_types.hpp"
#include "render/raster/stats.hpp"

namespace imgtool::render::raster::detail {

inline constexpr int kMaxVaryingsPadded = (kMaxVaryings + 7) / 8 * 8;

inline constexpr int kSpanLambda2 = 16384;  // offset of λ2 in the lambda row (= its capacity)

struct EdgeSetup {
    // E_i(p) = a_i·p_x + b_i·p_y + c_i on the fixed-point grid; inside when E_i + bias_i ≥ 0.
    std::int64_t a[3], b[3], c[3], bias[3];
};

struct TriangleSpan {
    EdgeSetup e;
    int px0, px1;  // pixel columns to test (inclusive)
    double inv_area;
    float z0, dz1, dz2;  // z = z0 + λ1·dz1 + λ2·dz2
    bool depth_test;
    CompareFunc depth_func;
    bool depth_write;
};

// Row with pixel-centre y `sy` (fixed point): writes the columns of the fragments that are
// covered and pass the depth test to hits, their depths to z, λ1 to lambda[k] and λ2 to
// lambda[kSpanLambda2 + k]; returns how many. Counts covered samples and depth-rejected fragments in st.
int rasterize_span(const TriangleSpan& s, std::int64_t sy, const float* zrow, std::uint32_t* hits,
                   float* z, float* lambda, RasterStats& st, bool simd);
int rasterize_span_scalar(const TriangleSpan& s, std::int64_t sy, const float* zrow,
                          std::uint32_t* hits, float* z, float* lambda, RasterStats& st);
int rasterize_span_avx2(const TriangleSpan& s, std::int64_t sy, const float* zrow,
                        std::uint32_t* hits, float* z, float* lambda, RasterStats& st);

// A triangle's varyings as a0 and the differences d1 = a1 − a0, d2 = a2 − a0, padded with zeros
// to a multiple of 8 floats (the AVX2 width).
struct VaryingSetup {
    alignas(32) float a0[kMaxVaryingsPadded];
    alignas(32) float d1[kMaxVaryingsPadded];
    alignas(32) float d2[kMaxVaryingsPadded];
    int blocks = 0;  // 8-float blocks in use
};
void setup_varyings(const float* v0, const float* v1, const float* v2, int n, VaryingSetup& s);
// out[k] = (a0[k] + b·d1[k]) + c·d2[k] for the used blocks — scalar, or AVX2 with the same
// separate multiplies and adds in the same order (bit-identical results).
void interpolate_varyings(const VaryingSetup& s, float b, float c, float* out, bool avx2);

// Per-thread scratch rows for the span outputs (16384 entries: any framebuffer width).
std::uint32_t* span_hits_buffer();
float* span_depth_buffer();
float* span_lambda_buffer();

}  // namespace imgtool::render::raster::detail
