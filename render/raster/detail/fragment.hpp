// The fragment stage (private to render/raster): colour of one fragment from its interpolated
// varyings, and the per-fragment operations of OpenGL 2.1 §4.1 in their order: scissor (the
// rasterizer clips its rectangle to the box), alpha test, stencil test, depth test, blending,
// colour write mask. Without alpha and stencil tests the depth test runs first, before shading
// (early depth, in the span kernel); with them, after shading in GL's order.
#pragma once

#include <algorithm>
#include <cstdint>

#include "render/raster/detail/batch.hpp"

namespace imgtool::render::raster::detail {

inline bool depth_passes(CompareFunc f, float z, float stored) {
    switch (f) {
        case CompareFunc::never: return false;
        case CompareFunc::less: return z < stored;
        case CompareFunc::equal: return z == stored;
        case CompareFunc::lequal: return z <= stored;
        case CompareFunc::greater: return z > stored;
        case CompareFunc::notequal: return z != stored;
        case CompareFunc::gequal: return z >= stored;
        case CompareFunc::always: return true;
    }
    return false;
}

// The fragment's colour (rgba) from the perspective-corrected varyings `v`: per-pixel lighting
// (Phong shading) or the interpolated lit colours, then texturing (the hook multiplies the
// primary colour, §3.9 MODULATE), then the separate specular colour is added (§3.10).
// `deriv`: the screen-space derivatives ∂s/∂x, ∂t/∂x, ∂s/∂y, ∂t/∂y of the texture coordinates
// at the fragment (for the level of detail, §3.8.8), used when the texture unit is on.
void shade_fragment(const FragmentState& fs, const float* v, bool back, const float deriv[4], float out[4]);

// §4.1.4: the alpha test.
inline bool alpha_passes(const FragmentState& fs, float alpha) {
    return !fs.alpha_test || depth_passes(fs.alpha_func, alpha, fs.alpha_ref);
}

// §4.1.5: the stencil operation on a stored value (clamped incr/decr, wrapping variants).
inline std::uint8_t stencil_apply(StencilOp op, std::uint8_t v, std::uint8_t ref) {
    switch (op) {
        case StencilOp::keep: return v;
        case StencilOp::zero: return 0;
        case StencilOp::replace: return ref;
        case StencilOp::incr: return v == 255 ? v : std::uint8_t(v + 1);
        case StencilOp::decr: return v == 0 ? v : std::uint8_t(v - 1);
        case StencilOp::invert: return std::uint8_t(~v);
        case StencilOp::incr_wrap: return std::uint8_t(v + 1);
        case StencilOp::decr_wrap: return std::uint8_t(v - 1);
    }
    return v;
}

inline void stencil_update(const FragmentState& fs, StencilOp op, std::uint8_t& stored) {
    const std::uint8_t next = stencil_apply(op, stored, fs.stencil_ref);
    stored = std::uint8_t((stored & ~fs.stencil_write_mask) | (next & fs.stencil_write_mask));
}

// The per-sample tests of §4.1.5–4.1.6 in order: stencil test ((ref & mask) func (stored & mask);
// fail → sfail), depth test (fail → dpfail), pass → dppass and the depth write. Returns whether
// the sample goes on to blending. Used where the depth test cannot run before shading.
inline bool stencil_and_depth(const FragmentState& fs, float z, float& depth, std::uint8_t& stencil) {
    if (fs.stencil_test) {
        const int ref = fs.stencil_ref & fs.stencil_value_mask;
        const int stored = stencil & fs.stencil_value_mask;
        if (!depth_passes(fs.stencil_func, float(ref), float(stored))) {
            stencil_update(fs, fs.stencil_fail, stencil);
            return false;
        }
    }
    if (fs.depth_test && !depth_passes(fs.depth_func, z, depth)) {
        if (fs.stencil_test) stencil_update(fs, fs.depth_fail, stencil);
        return false;
    }
    if (fs.stencil_test) stencil_update(fs, fs.depth_pass, stencil);
    if (fs.depth_test && fs.depth_write) depth = z;
    return true;
}

// §4.1.8: one blend factor (rgb in f[0..2], alpha in f[3]) for source s and destination d.
inline void blend_factor(BlendFactor b, const float s[4], const float d[4], const float c[4], float f[4]) {
    switch (b) {
        case BlendFactor::zero: f[0] = f[1] = f[2] = f[3] = 0; return;
        case BlendFactor::one: f[0] = f[1] = f[2] = f[3] = 1; return;
        case BlendFactor::src_color: for (int k = 0; k < 4; ++k) f[k] = s[k]; return;
        case BlendFactor::one_minus_src_color: for (int k = 0; k < 4; ++k) f[k] = 1 - s[k]; return;
        case BlendFactor::dst_color: for (int k = 0; k < 4; ++k) f[k] = d[k]; return;
        case BlendFactor::one_minus_dst_color: for (int k = 0; k < 4; ++k) f[k] = 1 - d[k]; return;
        case BlendFactor::src_alpha: f[0] = f[1] = f[2] = f[3] = s[3]; return;
        case BlendFactor::one_minus_src_alpha: f[0] = f[1] = f[2] = f[3] = 1 - s[3]; return;
        case BlendFactor::dst_alpha: f[0] = f[1] = f[2] = f[3] = d[3]; return;
        case BlendFactor::one_minus_dst_alpha: f[0] = f[1] = f[2] = f[3] = 1 - d[3]; return;
        case BlendFactor::constant_color: for (int k = 0; k < 4; ++k) f[k] = c[k]; return;
        case BlendFactor::one_minus_constant_color: for (int k = 0; k < 4; ++k) f[k] = 1 - c[k]; return;
        case BlendFactor::constant_alpha: f[0] = f[1] = f[2] = f[3] = c[3]; return;
        case BlendFactor::one_minus_constant_alpha: f[0] = f[1] = f[2] = f[3] = 1 - c[3]; return;
        case BlendFactor::src_alpha_saturate: {  // (i, i, i, 1), i = min(A_s, 1 − A_d)
            const float i = std::min(s[3], 1 - d[3]);
            f[0] = f[1] = f[2] = i;
            f[3] = 1;
            return;
        }
    }
}

// Writes a shaded fragment to one sample: blending (§4.1.8, C = C_s·S + C_d·D; with
// SRC_ALPHA / ONE_MINUS_SRC_ALPHA the course's Destination = (1 − Sα)·Destination + Sα·Source),
// clamped to [0, 1] for GL's fixed-point semantics, then the colour write mask (§4.2.2).
inline void write_color(const FragmentState& fs, const float c[4], float* dst) {
    float out[4];
    if (fs.blend) {
        float sf[4] = {1, 1, 1, 1}, df[4] = {0, 0, 0, 0};
        blend_factor(fs.blend_src, c, dst, fs.blend_color, sf);
        blend_factor(fs.blend_dst, c, dst, fs.blend_color, df);
        for (int k = 0; k < 4; ++k) {
            out[k] = c[k] * sf[k] + dst[k] * df[k];
            if (fs.clamp) out[k] = std::clamp(out[k], 0.0f, 1.0f);
        }
    } else {
        std::copy(c, c + 4, out);
    }
    if (fs.color_write[0] && fs.color_write[1] && fs.color_write[2] && fs.color_write[3]) {
        std::copy(out, out + 4, dst);
        return;
    }
    for (int k = 0; k < 4; ++k)
        if (fs.color_write[k]) dst[k] = out[k];
}

}  // namespace imgtool::render::raster::detail
