// The span shader built for AVX2 (see detail/span_shader.hpp): the same source as the portable
// build, compiled for the AVX2 target without FMA, so the compiler cannot contract a·b + c and
// the results equal the portable build's bit for bit. Called only when the CPU has AVX2.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "render/raster/detail/span_shader.hpp"

#if defined(__x86_64__) || defined(__i386__)
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
#define IMGTOOL_SPAN_NS span_avx2
#define IMGTOOL_SPAN_AVX 1
#include "render/raster/detail/span_shader_impl.hpp"
#undef IMGTOOL_SPAN_AVX
#undef IMGTOOL_SPAN_NS
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#else
// Not x86: the portable build stands in (never called: chosen_simd() reports scalar).
namespace imgtool::render::raster::detail::span_avx2 {
void sample_texture_span(const SamplerView& v, int n, const float* s, const float* t, const float* d, float* o) {
    span_portable::sample_texture_span(v, n, s, t, d, o);
}
void shade_span(const SpanShadeSetup& su, int n, const float* l1, const float* l2, float* o) {
    span_portable::shade_span(su, n, l1, l2, o);
}
}  // namespace imgtool::render::raster::detail::span_avx2
#endif
