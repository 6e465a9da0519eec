// Fixed-function lighting (see lighting.hpp): the lighting equation of OpenGL 2.1 §2.14.1 with
// the separate specular colour, colour material (§2.14.3) and colour clamping (§2.14.6), plus
// the course's Phong specular term max(<l, r_v>, 0)^s as an alternative.
#include "render/raster/lighting.hpp"

#include <algorithm>
#include <cmath>

namespace imgtool::render::raster {

namespace {

constexpr float kRadiansPerDegree = 3.14159265358979323846f / 180.0f;

inline float clamp01(float v) { return std::min(std::max(v, 0.0f), 1.0f); }

// x^e for x > 0. The common exponents avoid pow: 0 (GL's initial shininess and spot exponent)
// and the integers of GL's range [0, 128] (binary powering: at most 14 multiplications, inline,
// about twice as fast per light as the call, within ~1e-5 relative of pow at e = 128).
inline float power(float x, float e) {
    if (e == 0) return 1;
    if (e > 0 && e <= 128 && e == static_cast<float>(static_cast<int>(e))) {
        float r = 1;
        for (unsigned k = static_cast<unsigned>(e);;) {
            if (k & 1) r *= x;
            if ((k >>= 1) == 0) return r;
            x *= x;
        }
    }
    return std::pow(x, e);
}

inline bool rgb_zero(const Vec4f& a, const Vec4f& b) {
    return a.x * b.x == 0 && a.y * b.y == 0 && a.z * b.z == 0;
}

}  // namespace

// Initial state of table 6.x (GL 2.1 tables 6.9–6.11): every light has black diffuse and
// specular colours except light 0, whose are white; all lights start disabled.
LightingState::LightingState() {
    lights[0].diffuse = {1, 1, 1, 1};
    lights[0].specular = {1, 1, 1, 1};
}

// §2.14.1: without two-sided lighting every face is lit with the front material, so the back
// material (and colour material aimed only at the back) matters only when two_side is on.
// §2.14.3: the current colour replaces the selected parameter(s) of the faces chosen by
// glColorMaterial, all four components.
MaterialParams effective_material(const LightingState& s, bool back_face, const Vec4f& current_color) {
    const bool use_back = back_face && s.two_side;
    MaterialParams m = use_back ? s.back : s.front;
    const unsigned face_bit = use_back ? 2u : 1u;
    if (!s.color_material || (s.color_material_faces & face_bit) == 0) return m;
    switch (s.color_material_mode) {
        case ColorMaterialMode::ambient: m.ambient = current_color; break;
        case ColorMaterialMode::diffuse: m.diffuse = current_color; break;
        case ColorMaterialMode::specular: m.specular = current_color; break;
        case ColorMaterialMode::emission: m.emission = current_color; break;
        case ColorMaterialMode::ambient_and_diffuse:
            m.ambient = current_color;
            m.diffuse = current_color;
            break;
    }
    return m;
}

// §2.14.1 term by term. The per-light colours are summed first and multiplied by the material
// once at the end (a_cm·Σ k_i a_cli instead of Σ k_i a_cm a_cli): the same value up to
// rounding, with three multiplications per light and term fewer.
LitColor light_point(const LightingState& s, const MaterialParams& m, Vec3f p, Vec3f n) {
    const bool course = s.specular_model == SpecularModel::course;

    // The second vector of the specular term, fixed for this point:
    //   gl: VP_e, the unit vector towards the eye (the eye sits at the origin of eye space), or
    //       (0,0,1) when the viewer is at infinity (LIGHT_MODEL_LOCAL_VIEWER false);
    //   course: r_v = d − 2<d,n>n, the viewing direction d = p̂ (eye → point) mirrored about n;
    //       always the true view direction, as the ray tracer's.
    Vec3f view{0, 0, 1};
    if (course) {
        const Vec3f d = normalize(p);
        view = d - (2 * dot(d, n)) * n;
    } else if (s.local_viewer) {
        view = normalize(-p);
    }

    Vec3f ambient_sum{}, diffuse_sum{}, specular_sum{};
    for (int i = 0; i < kMaxLights; ++i) {
        if (!s.enabled[i]) continue;
        const LightParams& light = s.lights[i];

        // VP_pli and att_i: a positional light (w ≠ 0) sits at position/w and is attenuated by
        // 1/(k0 + k1·d + k2·d²); a directional one (w = 0) shines from direction position.xyz.
        Vec3f vp;
        float k = 1;  // att_i · spot_i
        if (light.position.w != 0) {
            vp = xyz(light.position) * (1.0f / light.position.w) - p;
            const float d2 = dot(vp, vp);
            const float d = std::sqrt(d2);
            if (d > 0) vp = vp * (1.0f / d);
            k = 1.0f / (light.constant_attenuation + light.linear_attenuation * d +
                        light.quadratic_attenuation * d2);
        } else {
            vp = normalize(xyz(light.position));
        }

        // spot_i: 1 for cutoff 180; otherwise with c = −VP_pli·ŝ_dli (the cosine between the
        // spot axis and the direction from the light to the point) 0 when c < cos(cutoff),
        // else c^exponent (Mesa: max(c, 0)^exponent).
        if (light.spot_cutoff != 180) {
            const float c = -dot(vp, normalize(light.spot_direction));
            if (c < std::cos(light.spot_cutoff * kRadiansPerDegree)) continue;
            k *= power(std::max(c, 0.0f), light.spot_exponent);
        }
        if (k == 0) continue;

        ambient_sum = ambient_sum + xyz(light.ambient) * k;

        // n ⊙ VP_pli; f_i = 0 when it is 0, so a light behind the surface adds neither a
        // diffuse nor a specular term.
        const float n_vp = dot(n, vp);
        if (n_vp <= 0) continue;
        diffuse_sum = diffuse_sum + xyz(light.diffuse) * (k * n_vp);

        // Specular factor. gl: (n ⊙ ĥ)^s with ĥ = unit(VP_pli + VP_e); n·ĥ = n·h / |h|, and 0
        // when n·h ≤ 0 (Mesa; also keeps 0^0 out). course: max(<l, r_v>, 0)^s with l = VP_pli.
        float cos_spec;
        if (course) {
            cos_spec = dot(vp, view);
        } else {
            const Vec3f h = vp + view;
            const float n_h = dot(n, h);
            cos_spec = n_h > 0 ? n_h / length(h) : 0;
        }
        if (cos_spec <= 0) continue;
        specular_sum = specular_sum + xyz(light.specular) * (k * power(cos_spec, m.shininess));
    }

    // primary = e_cm + a_cm·a_cs + Σ (ambient + diffuse terms), alpha = d_cm.a;
    // secondary = Σ specular terms (separate specular colour).
    const Vec3f emission = xyz(m.emission), mat_ambient = xyz(m.ambient);
    const Vec3f rgb = emission + mat_ambient * (xyz(s.model_ambient) + ambient_sum) +
                      xyz(m.diffuse) * diffuse_sum;
    LitColor out{{rgb.x, rgb.y, rgb.z, m.diffuse.w}, xyz(m.specular) * specular_sum};
    if (!course) {  // §2.14.6: each colour clamped to [0, 1]
        out.primary = {clamp01(out.primary.x), clamp01(out.primary.y), clamp01(out.primary.z),
                       clamp01(out.primary.w)};
        out.secondary = {clamp01(out.secondary.x), clamp01(out.secondary.y),
                         clamp01(out.secondary.z)};
    }
    return out;
}

// Only the colour channels count: the alpha of the light products never reaches the result
// (alpha = d_cm.a), so a default material (specular (0,0,0,1)) under a white specular light is
// still unreachable in that term.
bool lights_reach_nothing(const LightingState& s, const MaterialParams& m) {
    for (int i = 0; i < kMaxLights; ++i) {
        if (!s.enabled[i]) continue;
        const LightParams& light = s.lights[i];
        if (!rgb_zero(light.ambient, m.ambient) || !rgb_zero(light.diffuse, m.diffuse) ||
            !rgb_zero(light.specular, m.specular))
            return false;
    }
    return true;
}

}  // namespace imgtool::render::raster
