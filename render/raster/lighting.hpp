// Fixed-function lighting: the state of glLight, glMaterial, glLightModel and glColorMaterial,
// and the lighting equation of OpenGL 2.1 §2.14.1 evaluated for one vertex (Gouraud) or one
// fragment (per-pixel Phong: the same equation with interpolated position and normal).
//
//   c = e_cm + a_cm·a_cs + Σ_i att_i · spot_i · [ a_cm·a_cli + (n ⊙ VP_pli)·d_cm·d_cli
//                                                + f_i·(n ⊙ ĥ_i)^s_rm · s_cm·s_cli ]
//
// with ⊙ the dot product clamped at 0, f_i = 1 when n ⊙ VP_pli ≠ 0, ĥ_i the unit half vector of
// VP_pli and VP_e (VP_e = (0,0,1) unless local_viewer), att_i = 1/(k0 + k1·d + k2·d²) for
// positional lights (1 for directional ones, w = 0), spot_i = (−VP_pli ⊙ ŝ_dli)^s_rli inside
// the cone of cutoff c_rli (1 when c_rli = 180, 0 outside); alpha = the diffuse alpha d_cm.a;
// the colour is clamped to [0, 1] (§2.14.6).
//
// SpecularModel::course replaces the specular factor by the course's Phong term
// max(<l, r_v>, 0)^s (r_v the viewing direction mirrored about n, render/scene/SCENE.md), and
// leaves the colour unclamped (linear radiance like the ray tracer's); nothing else differs.
#pragma once

#include <array>

#include "render/raster/vecf.hpp"

namespace imgtool::render::raster {

inline constexpr int kMaxLights = 8;

// glLight parameters, stored in eye coordinates (position and spot direction are transformed
// by the modelview matrix current when they are set, §2.14.2).
struct LightParams {
    Vec4f ambient{0, 0, 0, 1};
    Vec4f diffuse{0, 0, 0, 1};   // light 0: (1,1,1,1), set by LightingState's constructor
    Vec4f specular{0, 0, 0, 1};  // light 0: (1,1,1,1)
    Vec4f position{0, 0, 1, 0};  // eye coordinates; w = 0: directional (towards the light)
    Vec3f spot_direction{0, 0, -1};
    float spot_exponent = 0;
    float spot_cutoff = 180;     // degrees, [0, 90] or 180
    float constant_attenuation = 1, linear_attenuation = 0, quadratic_attenuation = 0;
};

struct MaterialParams {
    Vec4f ambient{0.2f, 0.2f, 0.2f, 1};
    Vec4f diffuse{0.8f, 0.8f, 0.8f, 1};
    Vec4f specular{0, 0, 0, 1};
    Vec4f emission{0, 0, 0, 1};
    float shininess = 0;  // [0, 128] in GL; larger accepted for the course model
};

enum class ColorMaterialMode : unsigned char { ambient, diffuse, specular, emission, ambient_and_diffuse };
enum class SpecularModel : unsigned char { gl, course };

struct LightingState {
    LightingState();
    std::array<LightParams, kMaxLights> lights;
    std::array<bool, kMaxLights> enabled{};
    MaterialParams front, back;
    Vec4f model_ambient{0.2f, 0.2f, 0.2f, 1};
    bool local_viewer = false;
    bool two_side = false;
    bool color_material = false;  // glEnable(GL_COLOR_MATERIAL)
    ColorMaterialMode color_material_mode = ColorMaterialMode::ambient_and_diffuse;
    unsigned char color_material_faces = 3;  // bit 1 front, bit 2 back
    SpecularModel specular_model = SpecularModel::gl;
    // LIGHT_MODEL_COLOR_CONTROL (GL 1.2): false = SINGLE_COLOR (the default: primary +
    // secondary summed and clamped per vertex, then interpolated and textured as one colour),
    // true = SEPARATE_SPECULAR_COLOR (textures modulate the primary only, the secondary is added
    // after texturing — the ray tracer's "a texture multiplies kd and ka").
    bool separate_specular = false;
};

// The two colours of GL's lighting (§2.14.1): primary = emission + ambient + diffuse terms
// (alpha = d_cm.a), secondary = the specular sum. With SINGLE_COLOR (LightingState::
// separate_specular false) the caller sums them per vertex, clamped to [0, 1] in gl mode; with
// SEPARATE_SPECULAR_COLOR texturing modulates the primary only, then the secondary is added.
struct LitColor {
    Vec4f primary;
    Vec3f secondary;
};

// The material of one face with the current colour applied when colour material is on.
MaterialParams effective_material(const LightingState& s, bool back_face, const Vec4f& current_color);

// Lights one point: eye-space position `p` and unit normal `n` (already flipped for back
// faces by the caller), with material `m`. Only enabled lights contribute.
LitColor light_point(const LightingState& s, const MaterialParams& m, Vec3f p, Vec3f n);

// True when no enabled light can add anything to material m (so lighting reduces to
// emission + ambient and per-vertex work can be skipped): every enabled light is black in the
// terms the material reflects.
bool lights_reach_nothing(const LightingState& s, const MaterialParams& m);

}  // namespace imgtool::render::raster
