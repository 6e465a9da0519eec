// The fragment stage (private to render/raster): colour of one fragment from its interpolated
// varyings, and the per-fragment operations of OpenGL 2.1 §4.1 in their order. Part 1 has the
// depth test (§4.1.6, all eight functions, depth write mask) and the colour write mask (§4.2.2);
// the scissor, alpha and stencil tests and blending of part 2 slot in where the comments say.
#pragma once

#include <algorithm>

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
void shade_fragment(const FragmentState& fs, const float* v, bool back, float out[4]);

// Writes a shaded fragment to one sample: [scissor, alpha, stencil: part 2], the depth was tested
// by the caller (early, before shading), [blending: part 2], colour write mask.
inline void write_color(const FragmentState& fs, const float c[4], float* dst) {
    if (fs.color_write[0] && fs.color_write[1] && fs.color_write[2] && fs.color_write[3]) {
        std::copy(c, c + 4, dst);
        return;
    }
    for (int k = 0; k < 4; ++k)
        if (fs.color_write[k]) dst[k] = c[k];
}

}  // namespace imgtool::render::raster::detail
