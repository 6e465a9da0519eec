// The rasterizer's texture unit (OpenGL 2.1 §2.11.4 texture-coordinate generation, §3.8 texturing,
// §3.8.13 texture environments): the bound texture object (an RGBA image with its mip-map pyramid
// and sampler state, render/scene/texture.hpp), the texture environment, and texgen for s and t.
//
// Textures are RGBA internally (alpha 1 where the image has none), so the RGBA rows of the
// texture-function table 3.22 apply: with C_p, A_p the incoming fragment colour, C_s, A_s the
// texel and C_c the environment colour,
//   REPLACE  C = C_s,                       A = A_s
//   MODULATE C = C_p·C_s,                   A = A_p·A_s
//   DECAL    C = C_p·(1 − A_s) + C_s·A_s,   A = A_p
//   BLEND    C = C_p·(1 − C_s) + C_c·C_s,   A = A_p·A_s
#pragma once

#include <memory>

#include "render/raster/vecf.hpp"
#include "render/scene/scene.hpp"
#include "render/scene/texture.hpp"

namespace imgtool::render::raster {

enum class TexEnvMode : unsigned char { replace, modulate, decal, blend };
// §2.11.4: OBJECT_LINEAR (s = plane · object position), EYE_LINEAR (s = plane' · eye position,
// plane' = plane · M⁻¹ of the modelview at specification), SPHERE_MAP (the course's sphere
// mapping: s, t = r_x / m + ½, r_y / m + ½ with r the eye vector mirrored about the normal and
// m = 2·|r + (0, 0, 1)|).
enum class TexGenMode : unsigned char { object_linear, eye_linear, sphere_map };

struct TexGen {
    bool enabled = false;
    TexGenMode mode = TexGenMode::eye_linear;
    Vec4f object_plane, eye_plane;  // eye plane already multiplied by the inverse modelview
};

// A texture object: an image texture and its sampler (GL keeps the parameters per object).
struct TextureObject {
    std::shared_ptr<const Texture> texture;  // kind image, with levels
    SamplerState sampler;
};

// What a draw's fragments need of the unit (frozen at draw time).
struct TextureUnitState {
    std::shared_ptr<const Texture> texture;  // null: texturing off for the draw
    SamplerState sampler;
    TexEnvMode env = TexEnvMode::modulate;
    Vec4f env_color{0, 0, 0, 0};
};

// The texture function of table 3.22 (RGBA rows) on the fragment colour `p` with texel `s`.
Vec4f apply_tex_env(TexEnvMode mode, const Vec4f& p, const Vec4f& s, const Vec4f& env_color);

// Sphere-map coordinates (s, t) from the unit eye-space position direction u and unit normal n.
void sphere_map(const Vec3f& u, const Vec3f& n, float& s, float& t);

}  // namespace imgtool::render::raster
