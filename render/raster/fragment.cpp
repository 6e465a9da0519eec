// Fragment colour (see detail/fragment.hpp).
#include "render/raster/detail/fragment.hpp"

namespace imgtool::render::raster::detail {

void shade_fragment(const FragmentState& fs, const float* v, bool back, const float deriv[4], float out[4]) {
    const VaryingLayout& L = fs.layout;
    Vec4f primary{v[L.primary], v[L.primary + 1], v[L.primary + 2], v[L.primary + 3]};
    Vec3f secondary{0, 0, 0};
    if (fs.constant_light) {
        primary = fs.constant_color.primary;  // no light reaches the material: no lighting math
    } else if (L.eye_normal >= 0) {
        // Per-pixel Phong: the lighting equation of §2.14.1 at the fragment, with the
        // interpolated normal renormalised; back faces of two-sided lighting use the back
        // material and the reversed normal, as per-vertex lighting does.
        const LightingState& ls = *fs.light_state;
        const bool use_back = back && ls.two_side;
        Vec3f n = normalize(Vec3f{v[L.eye_normal], v[L.eye_normal + 1], v[L.eye_normal + 2]});
        if (use_back) n = -n;
        const MaterialParams m = effective_material(ls, use_back, primary);
        const LitColor lc = light_point(ls, m, {v[L.eye_pos], v[L.eye_pos + 1], v[L.eye_pos + 2]}, n);
        primary = lc.primary;
        secondary = lc.secondary;
        if (!fs.separate_specular) {  // SINGLE_COLOR: one colour before texturing
            primary.x += secondary.x;
            primary.y += secondary.y;
            primary.z += secondary.z;
            secondary = {0, 0, 0};
        }
    } else if (L.secondary >= 0) {
        secondary = {v[L.secondary], v[L.secondary + 1], v[L.secondary + 2]};
    }
    if (fs.tex.texture) {
        // The texture unit: λ from the derivatives (§3.8.8), the filtered texel, the texture
        // function of table 3.22 on the primary colour (the secondary is added after, §3.10).
        const float s = v[L.texcoord], t = v[L.texcoord + 1];
        Vec4f texel;
        if (fs.tex_view.usable) {
            float rgba[4];
            sample_texture_span(fs.tex_view, 1, &s, &t, deriv, rgba, false);
            texel = {rgba[0], rgba[1], rgba[2], rgba[3]};
        } else {  // beyond the single-precision path's size: the double-precision lookup
            const Texture& tex = *fs.tex.texture;
            const double lambda = texture_lod(deriv[0], deriv[1], deriv[2], deriv[3], tex.width, tex.height);
            const Vec4 d = sample_rgba(tex, s, t, lambda, fs.tex.sampler);
            texel = {float(d.x), float(d.y), float(d.z), float(d.w)};
        }
        primary = apply_tex_env(fs.tex.env, primary, texel, fs.tex.env_color);
    }
    if (fs.texture) {
        const Vec3f f = fs.texture({v[L.world_pos], v[L.world_pos + 1], v[L.world_pos + 2]},
                                   v[L.texcoord], v[L.texcoord + 1]);
        primary.x *= f.x;
        primary.y *= f.y;
        primary.z *= f.z;
    }
    out[0] = primary.x;
    out[1] = primary.y;
    out[2] = primary.z;
    out[3] = primary.w;
    if (L.eye_normal >= 0 || L.secondary >= 0) {  // the separate specular colour (§3.10)
        out[0] += secondary.x;
        out[1] += secondary.y;
        out[2] += secondary.z;
    }
    if (fs.clamp)
        for (int k = 0; k < 4; ++k) out[k] = std::clamp(out[k], 0.0f, 1.0f);
}

}  // namespace imgtool::render::raster::detail
