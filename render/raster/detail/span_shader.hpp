// The span shader (private to render/raster): colours of a run of fragments of one triangle row
// at once — perspective-correct weights, the interpolated colour, the texture unit's lookup (the
// level of detail of OpenGL 2.1 §3.8.8, the wrap modes of §3.8.7, NEAREST/LINEAR within a level
// and the four mip-map filters, in single precision) and the texture function of table 3.22 —
// eight fragments per step in structure-of-arrays form for the weights, levels, texel indices and
// filter weights, then texel fetch and filtering per fragment on RGBA four-vectors.
//
// Two builds of one source (detail/span_shader_impl.hpp): the portable one (x86-64 baseline)
// and one for AVX2, picked at run time. Both do the same IEEE operations in the same order (no
// FMA contraction), so their results are identical bit for bit, which the tests check; the single-
// fragment paths of the rasterizer (multisampling, lines, points, per-pixel lighting) call the
// same texture lookup with one fragment, so a texel does not depend on the path that fetched it.
//
// Used where per-fragment work is the texture unit and the interpolated colour: no per-pixel
// lighting, no procedural texture hook (span_shader_applies).
#pragma once

#include <cstdint>

#include "render/raster/detail/raster_kernels.hpp"
#include "render/raster/texture_unit.hpp"

namespace imgtool::render::raster::detail {

// A texture object seen by the span shader: level pointers and sizes of the pyramid, the sampler
// reduced to what the lookup branches on. Built once per draw (make_sampler_view); `usable` is
// false for textures the single-precision path does not take (more than 2^28 texels).
struct SamplerView {
    static constexpr int kMaxLevels = 32;
    bool usable = false;
    const float* data[kMaxLevels] = {};  // level i: max(1, w0 >> i) × max(1, h0 >> i) RGBA texels
    int levels = 0;
    int w0 = 0, h0 = 0;
    bool pow2 = false;            // w0 and h0 powers of two (so is every level)
    float threshold = 0;          // c of §3.8.9: λ ≤ c magnifies
    bool mag_linear = true;       // MAG_FILTER LINEAR
    bool min_linear = true;       // within a level when minified: LINEAR / LINEAR_MIPMAP_*
    enum class Mip : unsigned char { none, nearest, linear } mip = Mip::none;
    // λ decides something (mip-mapping, or different filters for magnification and
    // minification); otherwise the lookup skips the derivatives.
    bool needs_lod = true;
    TextureWrap wrap_s = TextureWrap::repeat, wrap_t = TextureWrap::repeat;
    int max_anisotropy = 1;       // > 1: sample_texture_span takes the anisotropic lookup
};
SamplerView make_sampler_view(const Texture& texture, const SamplerState& sampler);

// Screen-space gradients of s/w, t/w and q/w over a triangle (all linear in window x, y), from
// which a fragment's ∂(s/q)/∂x = (w/q)·(∂(s/w)/∂x − (s/q)·∂(q/w)/∂x) follows (the quotient rule;
// with q = 1, ∂s/∂x = w·(∂(s/w)/∂x − s·∂(1/w)/∂x)).
struct TexGradients {
    bool on = false;
    float sw[2] = {0, 0}, tw[2] = {0, 0}, iw[2] = {0, 0};  // ∂/∂x, ∂/∂y; iw: of q/w
};

// The texture lookup for n fragments: coordinates s[k], t[k] and the derivatives
// deriv[4k..4k+3] = ∂s/∂x, ∂t/∂x, ∂s/∂y, ∂t/∂y → RGBA texels out[4k..4k+3]. λ = ½·log2 ρ² with
// ρ² = max((∂u/∂x)² + (∂v/∂x)², (∂u/∂y)² + (∂v/∂y)²), u = s·w0, v = t·h0 (eq. 3.20; log2 to
// about 4·10⁻⁷); non-finite coordinates read texel (0, 0); coordinates beyond ±2^24 texels
// are clamped there (a float has no fraction left at that size).
//
// With max_anisotropy N > 1 (EXT_texture_filter_anisotropic, in the way its specification
// suggests): the footprint's axes have lengths P_x = √((∂u/∂x)² + (∂v/∂x)²) and P_y likewise;
// with P_max, P_min the longer and shorter, K = min(⌈P_max / P_min⌉, N) lookups at
// (s, t) + ((k + ½)/K − ½)·(∂s, ∂t along the long axis), k = 0 … K − 1, each with that axis's
// derivatives divided by K (so λ = log2 max(P_max / K, P_min)), are averaged. K = 1 is the
// isotropic lookup exactly.
void sample_texture_span(const SamplerView& view, int n, const float* s, const float* t, const float* deriv,
                         float* out, bool avx2);

// Where shade_span writes when the fragments go straight to the colour buffer (no alpha or
// stencil test after shading): blending of §4.1.8 and the colour mask of §4.2.2, exactly as
// write_color (detail/fragment.hpp) does them.
struct SpanWrite {
    float* row = nullptr;                 // the colour row (RGBA per pixel)
    const std::uint32_t* hits = nullptr;  // the fragments' pixel columns
    bool blend = false;
    BlendFactor src = BlendFactor::one, dst = BlendFactor::zero;
    float constant[4] = {0, 0, 0, 0};
    bool clamp = true;
    bool mask[4] = {true, true, true, true};
};

// What one triangle's fragments need: varyings (of vertices 0, 1, 2 as a0, d1, d2), 1/w at
// the vertices, where the colours are, flat shading's provoking colours, the texture unit.
struct SpanShadeSetup {
    const VaryingSetup* vs = nullptr;
    float iw[3] = {0, 0, 0};
    int primary = -1, secondary = -1, texcoord = -1;  // varying offsets (−1: absent)
    bool projective = false;  // q ≠ 1 at a vertex: s/q, t/q per fragment (else q = 1 exactly)
    const float* flat_primary = nullptr;    // flat shading: the provoking vertex's rgba
    const float* flat_secondary = nullptr;  // and its separate specular rgb (or null)
    bool clamp = true;
    const SamplerView* tex = nullptr;  // null: untextured
    TexGradients grad;
    TexEnvMode env = TexEnvMode::modulate;
    float env_color[4] = {0, 0, 0, 0};
    const SpanWrite* write = nullptr;  // null: colours to the caller's rgba array
};

// Colours of n fragments with screen-space barycentrics l1[k], l2[k] (of vertices 1 and 2) into rgba[4k..4k+3] — or, with setup.write, blended into the colour row at
// write->hits[k] (rgba unused): the same formulas as shade_fragment and write_color
// (detail/fragment.hpp).
void shade_span(const SpanShadeSetup& setup, int n, const float* l1, const float* l2, float* rgba, bool avx2);

// Fragments per shade_span call of the rasterizer (its scratch is on the stack).
inline constexpr int kShadeChunk = 64;

// Both builds (the tests compare them).
namespace span_portable {
void sample_texture_span(const SamplerView&, int, const float*, const float*, const float*, float*);
void shade_span(const SpanShadeSetup&, int, const float*, const float*, float*);
}  // namespace span_portable
namespace span_avx2 {
void sample_texture_span(const SamplerView&, int, const float*, const float*, const float*, float*);
void shade_span(const SpanShadeSetup&, int, const float*, const float*, float*);
}  // namespace span_avx2

}  // namespace imgtool::render::raster::detail
