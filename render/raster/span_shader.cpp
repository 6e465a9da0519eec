// The span shader's portable build and the dispatch (see detail/span_shader.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "render/raster/detail/span_shader.hpp"

#if defined(__GNUC__)
// 32-byte vectors passed between the always-inline helpers of a non-AVX build: GCC and Clang note
// the ABI difference of such calls, which never happen across a boundary here.
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
#define IMGTOOL_SPAN_NS span_portable
#define IMGTOOL_SPAN_AVX 0
#include "render/raster/detail/span_shader_impl.hpp"
#undef IMGTOOL_SPAN_AVX
#undef IMGTOOL_SPAN_NS

namespace imgtool::render::raster::detail {

SamplerView make_sampler_view(const Texture& texture, const SamplerState& sampler) {
    SamplerView v;
    if (!texture.levels || texture.levels->empty()) return v;
    const auto& levels = *texture.levels;
    const TextureLevel& base = levels[0];
    if (base.width < 1 || base.height < 1 || std::int64_t(base.width) * base.height > (std::int64_t(1) << 28) ||
        levels.size() > std::size_t(SamplerView::kMaxLevels))
        return v;
    v.levels = int(levels.size());
    v.w0 = base.width;
    v.h0 = base.height;
    v.pow2 = (v.w0 & (v.w0 - 1)) == 0 && (v.h0 & (v.h0 - 1)) == 0;
    for (int i = 0; i < v.levels; ++i) {
        const TextureLevel& l = levels[std::size_t(i)];
        // The pyramid's sizes are the shifts the lookup computes (mipmap.hpp).
        if (l.width != std::max(1, base.width >> i) || l.height != std::max(1, base.height >> i) ||
            l.rgba.size() != std::size_t(l.width) * std::size_t(l.height) * 4)
            return SamplerView{};
        v.data[i] = l.rgba.data();
    }
    v.threshold = float(magnification_threshold(sampler));
    v.mag_linear = sampler.mag_filter == MagFilter::linear;
    switch (sampler.min_filter) {
        case MinFilter::nearest: v.min_linear = false; v.mip = SamplerView::Mip::none; break;
        case MinFilter::linear: v.min_linear = true; v.mip = SamplerView::Mip::none; break;
        case MinFilter::nearest_mipmap_nearest: v.min_linear = false; v.mip = SamplerView::Mip::nearest; break;
        case MinFilter::linear_mipmap_nearest: v.min_linear = true; v.mip = SamplerView::Mip::nearest; break;
        case MinFilter::nearest_mipmap_linear: v.min_linear = false; v.mip = SamplerView::Mip::linear; break;
        case MinFilter::linear_mipmap_linear: v.min_linear = true; v.mip = SamplerView::Mip::linear; break;
    }
    v.needs_lod = v.mip != SamplerView::Mip::none || v.min_linear != v.mag_linear;
    v.max_anisotropy = std::clamp(sampler.max_anisotropy, 1, 16);
    v.wrap_s = sampler.wrap_s;
    v.wrap_t = sampler.wrap_t;
    v.usable = true;
    return v;
}

void sample_texture_span(const SamplerView& view, int n, const float* s, const float* t, const float* deriv,
                         float* out, bool avx2) {
    if (avx2) span_avx2::sample_texture_span(view, n, s, t, deriv, out);
    else span_portable::sample_texture_span(view, n, s, t, deriv, out);
}

void shade_span(const SpanShadeSetup& setup, int n, const float* l1, const float* l2, float* rgba, bool avx2) {
    if (avx2) span_avx2::shade_span(setup, n, l1, l2, rgba);
    else span_portable::shade_span(setup, n, l1, l2, rgba);
}

}  // namespace imgtool::render::raster::detail
