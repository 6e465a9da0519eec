// The fixed-function lighting equation (OpenGL 2.1 §2.14.1, render/raster/lighting.hpp) term by
// term against values computed by hand, and its course model against the ray tracer's local
// shading (render/ray/shade.cpp) on random scenes.
#include "render/raster/lighting.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "render/ray/shade.hpp"
#include "render/scene/scene.hpp"

namespace imgtool::render::raster {
namespace {

constexpr float kTol = 1e-6f;

// Everything black and off, so that each test switches on exactly the term it checks.
LightingState dark_state() {
    LightingState s;
    s.model_ambient = {0, 0, 0, 1};
    s.lights[0] = LightParams{};
    return s;
}

MaterialParams black_material() {
    MaterialParams m;
    m.ambient = m.diffuse = m.specular = m.emission = {0, 0, 0, 1};
    return m;
}

void expect_rgb(Vec3f got, float r, float g, float b, float tol = kTol) {
    EXPECT_NEAR(got.x, r, tol);
    EXPECT_NEAR(got.y, g, tol);
    EXPECT_NEAR(got.z, b, tol);
}
void expect_rgba(Vec4f got, float r, float g, float b, float a, float tol = kTol) {
    expect_rgb(xyz(got), r, g, b, tol);
    EXPECT_NEAR(got.w, a, tol);
}

const Vec3f kUp{0, 0, 1};     // the normal of most cases
const Vec3f kOrigin{0, 0, 0};

// A directional light towards (0.6, 0, 0.8) (given unnormalised: only the direction counts):
// n·VP = 0.8 for n = +z, and the half vector with VP_e = (0,0,1) is (0.6, 0, 1.8), so
// n·ĥ = 1.8/√3.6 = 3/√10 and (n·ĥ)^4 = 0.81. White specular, black ambient and diffuse.
LightParams slanted_light() {
    LightParams l;
    l.position = {3, 0, 4, 0};
    l.specular = {1, 1, 1, 1};
    return l;
}

TEST(LightingState, InitialStateOfTheGlTables) {
    const LightingState s;
    expect_rgba(s.lights[0].diffuse, 1, 1, 1, 1);
    expect_rgba(s.lights[0].specular, 1, 1, 1, 1);
    for (int i = 1; i < kMaxLights; ++i) {
        expect_rgba(s.lights[i].diffuse, 0, 0, 0, 1);
        expect_rgba(s.lights[i].specular, 0, 0, 0, 1);
    }
    for (int i = 0; i < kMaxLights; ++i) {
        const LightParams& l = s.lights[i];
        expect_rgba(l.ambient, 0, 0, 0, 1);
        expect_rgba(l.position, 0, 0, 1, 0);
        expect_rgb(l.spot_direction, 0, 0, -1);
        EXPECT_EQ(l.spot_exponent, 0);
        EXPECT_EQ(l.spot_cutoff, 180);
        EXPECT_EQ(l.constant_attenuation, 1);
        EXPECT_EQ(l.linear_attenuation, 0);
        EXPECT_EQ(l.quadratic_attenuation, 0);
        EXPECT_FALSE(s.enabled[i]);
    }
    expect_rgba(s.model_ambient, 0.2f, 0.2f, 0.2f, 1);
    expect_rgba(s.front.ambient, 0.2f, 0.2f, 0.2f, 1);
    expect_rgba(s.front.diffuse, 0.8f, 0.8f, 0.8f, 1);
    expect_rgba(s.back.specular, 0, 0, 0, 1);
    EXPECT_EQ(s.front.shininess, 0);
}

TEST(LightPoint, EmissionOnly) {
    const LightingState s = dark_state();
    MaterialParams m = black_material();
    m.emission = {0.1f, 0.2f, 0.3f, 0.9f};
    m.diffuse.w = 0.7f;
    const LitColor c = light_point(s, m, {0, 0, -3}, kUp);
    expect_rgba(c.primary, 0.1f, 0.2f, 0.3f, 0.7f);
    expect_rgb(c.secondary, 0, 0, 0);
}

TEST(LightPoint, ModelAmbientOnly) {
    LightingState s = dark_state();
    s.model_ambient = {0.4f, 0.8f, 0.2f, 1};
    MaterialParams m = black_material();
    m.ambient = {0.5f, 0.25f, 1, 1};
    expect_rgba(light_point(s, m, {0, 0, -3}, kUp).primary, 0.2f, 0.2f, 0.2f, 1);
}

TEST(LightPoint, LightAmbientDoesNotDependOnTheNormal) {
    LightingState s = dark_state();
    s.enabled[2] = true;
    s.lights[2].ambient = {0.5f, 0.5f, 0.5f, 1};
    MaterialParams m = black_material();
    m.ambient = {0.2f, 0.4f, 0.6f, 1};
    expect_rgb(xyz(light_point(s, m, kOrigin, kUp).primary), 0.1f, 0.2f, 0.3f);
    // The light (towards +z) is behind a surface facing −z: the ambient term stays.
    expect_rgb(xyz(light_point(s, m, kOrigin, {0, 0, -1}).primary), 0.1f, 0.2f, 0.3f);
}

TEST(LightPoint, DiffuseAtAKnownAngle) {
    LightingState s = dark_state();
    s.enabled[0] = true;
    s.lights[0].position = {0.8f, 0, 0.6f, 0};  // n·VP = 0.6
    s.lights[0].diffuse = {1, 0.5f, 0.25f, 1};
    MaterialParams m = black_material();
    m.diffuse = {0.5f, 0.5f, 0.5f, 1};
    const LitColor c = light_point(s, m, kOrigin, kUp);
    expect_rgba(c.primary, 0.3f, 0.15f, 0.075f, 1);
    expect_rgb(c.secondary, 0, 0, 0);
    // The direction is normalised: (8, 0, 6) is the same light.
    s.lights[0].position = {8, 0, 6, 0};
    expect_rgba(light_point(s, m, kOrigin, kUp).primary, 0.3f, 0.15f, 0.075f, 1);
}

TEST(LightPoint, SpecularWithTheHalfVectorOfAViewerAtInfinity) {
    LightingState s = dark_state();
    s.enabled[0] = true;
    s.lights[0] = slanted_light();
    s.lights[0].specular = {1, 0.5f, 1, 1};
    MaterialParams m = black_material();
    m.specular = {0.5f, 0.5f, 0.2f, 1};
    m.shininess = 4;
    // (n·ĥ)^4 = 0.81, independent of the point.
    for (Vec3f p : {Vec3f{0, 0, -5}, Vec3f{-4, 0, -3}, Vec3f{7, -2, -1}}) {
        const LitColor c = light_point(s, m, p, kUp);
        expect_rgb(c.secondary, 0.405f, 0.2025f, 0.162f);
        expect_rgba(c.primary, 0, 0, 0, 1);
    }
}

TEST(LightPoint, SpecularWithTheHalfVectorOfALocalViewer) {
    LightingState s = dark_state();
    s.local_viewer = true;
    s.enabled[0] = true;
    s.lights[0] = slanted_light();
    MaterialParams m = black_material();
    m.specular = {1, 1, 1, 1};
    m.shininess = 4;
    // At p = (−4, 0, −3): VP_e = (0.8, 0, 0.6), h = (1.4, 0, 1.4), n·ĥ = 1/√2, ^4 = 0.25.
    expect_rgb(light_point(s, m, {-4, 0, -3}, kUp).secondary, 0.25f, 0.25f, 0.25f);
    // At p = (4, 0, −3): VP_e = (−0.8, 0, 0.6), h = (−0.2, 0, 1.4), n·ĥ = 1.4/√2, ^4 = 0.9604.
    expect_rgb(light_point(s, m, {4, 0, -3}, kUp).secondary, 0.9604f, 0.9604f, 0.9604f, 1e-5f);
    // On the axis the local viewer is the viewer at infinity: 0.81.
    expect_rgb(light_point(s, m, {0, 0, -3}, kUp).secondary, 0.81f, 0.81f, 0.81f, 1e-5f);
    s.local_viewer = false;
    expect_rgb(light_point(s, m, {-4, 0, -3}, kUp).secondary, 0.81f, 0.81f, 0.81f, 1e-5f);
}

TEST(LightPoint, ShininessAcrossTheRangeFollowsPow) {
    LightingState s = dark_state();
    s.enabled[0] = true;
    s.lights[0] = slanted_light();
    MaterialParams m = black_material();
    m.specular = {1, 1, 1, 1};
    const double n_h = 3 / std::sqrt(10.0);
    for (float e : {1.0f, 2.0f, 2.5f, 7.0f, 32.0f, 100.0f, 127.0f, 128.0f, 128.5f, 200.0f}) {
        m.shininess = e;
        const double want = std::pow(n_h, e);
        EXPECT_NEAR(light_point(s, m, kOrigin, kUp).secondary.y, want, 2e-5 * want) << e;
    }
}

TEST(LightPoint, ShininessZeroGivesTheFullSpecularColour) {
    LightingState s = dark_state();
    s.enabled[0] = true;
    s.lights[0] = slanted_light();
    s.lights[0].specular = {0.5f, 0.5f, 0.5f, 1};
    MaterialParams m = black_material();
    m.specular = {1, 0.5f, 1, 1};
    m.shininess = 0;
    expect_rgb(light_point(s, m, kOrigin, kUp).secondary, 0.5f, 0.25f, 0.5f);
}

TEST(LightPoint, ShininessZeroWithTheHalfVectorBehindGivesNoSpecular) {
    // n·VP > 0 but n·ĥ < 0: Mesa's convention (specular 0 when n·ĥ ≤ 0) rather than 0^0 = 1.
    LightingState s = dark_state();
    s.enabled[0] = true;
    s.lights[0].position = {1, 0, 0, 0};
    s.lights[0].specular = {1, 1, 1, 1};
    s.lights[0].diffuse = {1, 1, 1, 1};
    MaterialParams m = black_material();
    m.specular = {1, 1, 1, 1};
    m.diffuse = {1, 1, 1, 1};
    const Vec3f n = normalize(Vec3f{1, 0, -2});  // n·VP = 1/√5, n·(1,0,1) = −1/√5
    const LitColor c = light_point(s, m, kOrigin, n);
    const float diffuse = 1 / std::sqrt(5.0f);
    expect_rgb(xyz(c.primary), diffuse, diffuse, diffuse);
    expect_rgb(c.secondary, 0, 0, 0);
}

TEST(LightPoint, AttenuationAtAKnownDistance) {
    struct Case {
        float k0, k1, k2, expected;
    };
    // Light at (0, 0, 2), point at the origin: d = 2, att = 1/(k0 + 2 k1 + 4 k2).
    for (const Case& cs : {Case{2, 0, 0, 0.5f}, Case{0, 1, 0, 0.5f}, Case{0, 0, 1, 0.25f},
                           Case{1, 0.5f, 0.25f, 1.0f / 3}}) {
        SCOPED_TRACE(testing::Message() << cs.k0 << " " << cs.k1 << " " << cs.k2);
        LightingState s = dark_state();
        s.enabled[0] = true;
        LightParams& l = s.lights[0];
        l.position = {0, 0, 2, 1};
        l.constant_attenuation = cs.k0;
        l.linear_attenuation = cs.k1;
        l.quadratic_attenuation = cs.k2;
        l.diffuse = {1, 1, 1, 1};
        l.ambient = {0.5f, 0.5f, 0.5f, 1};
        MaterialParams m = black_material();
        m.diffuse = {0.5f, 0.5f, 0.5f, 1};
        m.ambient = {1, 0, 0, 1};
        // red: ambient 0.5·att; green, blue: diffuse 0.5·att (n·VP = 1).
        const float a = cs.expected * 0.5f;
        expect_rgb(xyz(light_point(s, m, kOrigin, kUp).primary), 2 * a, a, a);
        // The position is divided by w: (0, 0, 4, 2) is the same point.
        l.position = {0, 0, 4, 2};
        expect_rgb(xyz(light_point(s, m, kOrigin, kUp).primary), 2 * a, a, a);
    }
}

TEST(LightPoint, AttenuationAtDistanceFive) {
    LightingState s = dark_state();
    s.enabled[0] = true;
    s.lights[0].position = {0, 0, 0, 1};
    s.lights[0].constant_attenuation = 0;
    s.lights[0].quadratic_attenuation = 1;
    s.lights[0].diffuse = {1, 1, 1, 1};
    MaterialParams m = black_material();
    m.diffuse = {1, 1, 1, 1};
    // p = (3, 0, −4), |p| = 5, n towards the light: n·VP = 1, att = 1/25.
    const LitColor c = light_point(s, m, {3, 0, -4}, {-0.6f, 0, 0.8f});
    expect_rgb(xyz(c.primary), 0.04f, 0.04f, 0.04f);
}

TEST(LightPoint, DirectionalLightIgnoresAttenuation) {
    LightingState s = dark_state();
    s.enabled[0] = true;
    s.lights[0].position = {0, 0, 2, 0};
    s.lights[0].constant_attenuation = 0;
    s.lights[0].quadratic_attenuation = 4;  // would be 1/16 at distance 2
    s.lights[0].diffuse = {1, 1, 1, 1};
    MaterialParams m = black_material();
    m.diffuse = {0.5f, 0.5f, 0.5f, 1};
    expect_rgb(xyz(light_point(s, m, kOrigin, kUp).primary), 0.5f, 0.5f, 0.5f);
}

// A spot light at the eye pointing down −z; its ambient term (1 · material ambient 1) shows
// att·spot directly.
struct SpotScene {
    LightingState s = dark_state();
    MaterialParams m = black_material();
    SpotScene(float cutoff, float exponent) {
        s.enabled[0] = true;
        LightParams& l = s.lights[0];
        l.position = {0, 0, 0, 1};
        l.spot_direction = {0, 0, -1};
        l.spot_cutoff = cutoff;
        l.spot_exponent = exponent;
        l.ambient = {1, 1, 1, 1};
        m.ambient = {1, 1, 1, 1};
    }
    float at(Vec3f p) const { return light_point(s, m, p, kUp).primary.x; }
};

TEST(LightPoint, SpotInsideTheConeWithExponent) {
    // p = (1.5, 0, −2): the direction from the light is (0.6, 0, −0.8), c = 0.8 > cos 45°.
    EXPECT_NEAR(SpotScene(45, 3).at({1.5f, 0, -2}), 0.512f, kTol);
    EXPECT_NEAR(SpotScene(45, 1).at({1.5f, 0, -2}), 0.8f, kTol);
    EXPECT_NEAR(SpotScene(45, 0).at({1.5f, 0, -2}), 1, kTol);
    EXPECT_NEAR(SpotScene(45, 3).at({0, 0, -2}), 1, kTol);  // on the axis
    // The spot direction is normalised.
    SpotScene unnormalised(45, 3);
    unnormalised.s.lights[0].spot_direction = {0, 0, -7};
    EXPECT_NEAR(unnormalised.at({1.5f, 0, -2}), 0.512f, kTol);
}

TEST(LightPoint, SpotOutsideTheConeIsDark) {
    // c = 0.8 < cos 30° = 0.866: spot = 0, which removes the ambient term too.
    EXPECT_EQ(SpotScene(30, 0).at({1.5f, 0, -2}), 0);
    EXPECT_EQ(SpotScene(30, 2).at({0, 0, 2}), 0);  // behind the light
}

TEST(LightPoint, SpotExactlyAtTheCutoffIsInside) {
    // Cutoff 0: cos = 1 exactly, and a point on the axis has c = 1 exactly; the cone test is
    // c < cos(cutoff) → 0, so the boundary is lit.
    EXPECT_NEAR(SpotScene(0, 2).at({0, 0, -2}), 1, kTol);
    EXPECT_EQ(SpotScene(0, 2).at({0.01f, 0, -2}), 0);
}

TEST(LightPoint, SpotCutoff180IsUniform) {
    // Exponent and direction are ignored; even a point behind the light gets the full light.
    EXPECT_NEAR(SpotScene(180, 5).at({1.5f, 0, -2}), 1, kTol);
    EXPECT_NEAR(SpotScene(180, 5).at({0, 0, 2}), 1, kTol);
}

TEST(LightPoint, SpotAppliesToDirectionalLightsToo) {
    // §2.14.1 applies spot_i to every light; for a directional light VP_pli is its direction.
    SpotScene spot(45, 2);
    spot.s.lights[0].position = {0, 0, 1, 0};  // light travels along −z, the spot axis
    EXPECT_NEAR(spot.at(kOrigin), 1, kTol);
    spot.s.lights[0].spot_direction = {1, 0, 0};  // c = 0 < cos 45°
    EXPECT_EQ(spot.at(kOrigin), 0);
}

TEST(LightPoint, GlModeClampsAndCourseModeDoesNot) {
    LightingState s = dark_state();
    s.enabled[0] = true;
    s.lights[0].position = {0, 0, 1, 0};
    s.lights[0].specular = {3, 0.5f, 3, 1};
    MaterialParams m = black_material();
    m.emission = {2, -1, 0.5f, 1};
    m.diffuse.w = 1.5f;
    m.specular = {1, 1, 1, 1};
    m.shininess = 8;
    // VP = n = VP_e and r_v = n at p on the axis: both specular factors are 1.
    const Vec3f p{0, 0, -1};
    const LitColor gl = light_point(s, m, p, kUp);
    expect_rgba(gl.primary, 1, 0, 0.5f, 1);
    expect_rgb(gl.secondary, 1, 0.5f, 1);
    s.specular_model = SpecularModel::course;
    const LitColor course = light_point(s, m, p, kUp);
    expect_rgba(course.primary, 2, -1, 0.5f, 1.5f);
    expect_rgb(course.secondary, 3, 0.5f, 3);
}

TEST(LightPoint, AlphaIsTheDiffuseAlpha) {
    LightingState s = dark_state();
    s.model_ambient = {0.2f, 0.2f, 0.2f, 0.6f};
    s.enabled[0] = true;
    s.lights[0] = slanted_light();
    s.lights[0].ambient = {1, 1, 1, 0.8f};
    s.lights[0].diffuse = {1, 1, 1, 0.7f};
    MaterialParams m;
    m.emission = {0, 0, 0, 0.9f};
    m.ambient.w = 0.5f;
    m.specular.w = 0.4f;
    m.diffuse.w = 0.3f;
    EXPECT_NEAR(light_point(s, m, kOrigin, kUp).primary.w, 0.3f, kTol);
}

TEST(LightPoint, SumsTheEnabledLights) {
    LightingState s = dark_state();
    s.enabled[1] = s.enabled[6] = true;
    s.lights[1].position = {0, 0, 1, 0};  // n·VP = 1
    s.lights[1].diffuse = {0.25f, 0, 0, 1};
    s.lights[6].position = {0.8f, 0, 0.6f, 0};  // n·VP = 0.6
    s.lights[6].diffuse = {0.5f, 1, 0, 1};
    MaterialParams m = black_material();
    m.diffuse = {1, 1, 1, 1};
    expect_rgb(xyz(light_point(s, m, kOrigin, kUp).primary), 0.55f, 0.6f, 0);
}

TEST(LightPoint, LightBehindTheSurfaceHasNoDiffuseAndNoSpecular) {
    LightingState s = dark_state();
    s.enabled[0] = true;
    // VP = (5, 0, −1)/√26: n·VP < 0, yet h = VP + (0,0,1) has n·h > 0, so only f_i = 0 stops
    // the specular term.
    s.lights[0].position = {5, 0, -1, 0};
    s.lights[0].ambient = {0.25f, 0.25f, 0.25f, 1};
    s.lights[0].diffuse = s.lights[0].specular = {1, 1, 1, 1};
    MaterialParams m = black_material();
    m.ambient = m.diffuse = m.specular = {1, 1, 1, 1};
    m.shininess = 1;
    const LitColor c = light_point(s, m, kOrigin, kUp);
    expect_rgb(xyz(c.primary), 0.25f, 0.25f, 0.25f);
    expect_rgb(c.secondary, 0, 0, 0);
    // The same light in front of the surface does reach it (the check can fail).
    s.lights[0].position = {5, 0, 1, 0};
    EXPECT_GT(light_point(s, m, kOrigin, kUp).secondary.x, 0.5f);
}

TEST(LightPoint, DisabledLightsContributeNothing) {
    LightingState s;  // model ambient 0.2
    for (LightParams& l : s.lights) {
        l.position = {0, 0, 1, 0};
        l.ambient = l.diffuse = l.specular = {1, 1, 1, 1};
    }
    MaterialParams m;  // ambient 0.2, diffuse 0.8
    m.emission = {0.1f, 0, 0, 1};
    m.specular = {1, 1, 1, 1};
    const LitColor c = light_point(s, m, kOrigin, kUp);
    expect_rgba(c.primary, 0.14f, 0.04f, 0.04f, 1);
    expect_rgb(c.secondary, 0, 0, 0);
    s.enabled[3] = true;  // one of them on: ambient 0.2 + diffuse 0.8, specular 1
    const LitColor lit = light_point(s, m, kOrigin, kUp);
    expect_rgba(lit.primary, 1, 1, 1, 1);
    expect_rgb(lit.secondary, 1, 1, 1);
}

TEST(EffectiveMaterial, EachColourMaterialMode) {
    const Vec4f c{0.1f, 0.2f, 0.3f, 0.4f};
    LightingState s;
    s.front.specular = {0.5f, 0.5f, 0.5f, 1};
    s.front.emission = {0.6f, 0.6f, 0.6f, 1};
    s.color_material = true;
    const MaterialParams& f = s.front;
    struct Case {
        ColorMaterialMode mode;
        bool ambient, diffuse, specular, emission;
    };
    for (const Case& cs : {Case{ColorMaterialMode::ambient, true, false, false, false},
                           Case{ColorMaterialMode::diffuse, false, true, false, false},
                           Case{ColorMaterialMode::specular, false, false, true, false},
                           Case{ColorMaterialMode::emission, false, false, false, true},
                           Case{ColorMaterialMode::ambient_and_diffuse, true, true, false, false}}) {
        SCOPED_TRACE(static_cast<int>(cs.mode));
        s.color_material_mode = cs.mode;
        const MaterialParams m = effective_material(s, false, c);
        const auto check = [&](const Vec4f& got, bool replaced, const Vec4f& original) {
            const Vec4f want = replaced ? c : original;
            expect_rgba(got, want.x, want.y, want.z, want.w, 0);
        };
        check(m.ambient, cs.ambient, f.ambient);
        check(m.diffuse, cs.diffuse, f.diffuse);
        check(m.specular, cs.specular, f.specular);
        check(m.emission, cs.emission, f.emission);
        EXPECT_EQ(m.shininess, f.shininess);
    }
    s.color_material = false;
    expect_rgba(effective_material(s, false, c).diffuse, 0.8f, 0.8f, 0.8f, 1, 0);
}

TEST(EffectiveMaterial, ColourMaterialOnlyOnTheSelectedFaces) {
    const Vec4f c{0.1f, 0.2f, 0.3f, 0.4f};
    LightingState s;
    s.two_side = true;
    s.color_material = true;
    s.color_material_mode = ColorMaterialMode::diffuse;
    s.color_material_faces = 1;  // GL_FRONT
    expect_rgba(effective_material(s, false, c).diffuse, 0.1f, 0.2f, 0.3f, 0.4f, 0);
    expect_rgba(effective_material(s, true, c).diffuse, 0.8f, 0.8f, 0.8f, 1, 0);
    s.color_material_faces = 2;  // GL_BACK
    expect_rgba(effective_material(s, false, c).diffuse, 0.8f, 0.8f, 0.8f, 1, 0);
    expect_rgba(effective_material(s, true, c).diffuse, 0.1f, 0.2f, 0.3f, 0.4f, 0);
}

TEST(EffectiveMaterial, BackFaceUsesTheBackMaterialWithTwoSidedLighting) {
    LightingState s = dark_state();
    s.front.emission = {0.1f, 0.1f, 0.1f, 1};
    s.back.emission = {0.7f, 0.6f, 0.5f, 1};
    s.two_side = true;
    expect_rgba(effective_material(s, true, {}).emission, 0.7f, 0.6f, 0.5f, 1, 0);
    expect_rgba(effective_material(s, false, {}).emission, 0.1f, 0.1f, 0.1f, 1, 0);
    const MaterialParams back = effective_material(s, true, {});
    expect_rgb(xyz(light_point(s, back, kOrigin, {0, 0, -1}).primary), 0.7f, 0.6f, 0.5f);
    // One-sided lighting (§2.14.1): back faces are lit with the front material.
    s.two_side = false;
    expect_rgba(effective_material(s, true, {}).emission, 0.1f, 0.1f, 0.1f, 1, 0);
}

TEST(CourseModel, SpecularIsLightDotMirroredView) {
    LightingState s = dark_state();
    s.model_ambient = {0.1f, 0.1f, 0.1f, 1};
    s.enabled[0] = true;
    s.lights[0] = slanted_light();  // l = (0.6, 0, 0.8)
    s.lights[0].ambient = {0.2f, 0.2f, 0.2f, 1};
    s.lights[0].diffuse = {0.5f, 0.5f, 0.5f, 1};
    MaterialParams m = black_material();
    m.emission = {0.05f, 0, 0, 1};
    m.ambient = m.diffuse = m.specular = {1, 1, 1, 1};
    m.shininess = 4;
    struct Case {
        Vec3f p;
        float gl, course;
    };
    // p = (0,0,−1): d = −z, r_v = +z, <l,r_v> = 0.8 → 0.4096 (gl: (n·ĥ)^4 = 0.81).
    // p = (4,0,−3): d = (0.8,0,−0.6), r_v = (0.8,0,0.6), <l,r_v> = 0.96 → 0.84934656.
    for (const Case& cs : {Case{{0, 0, -1}, 0.81f, 0.4096f}, Case{{4, 0, -3}, 0.81f, 0.84934656f}}) {
        s.local_viewer = false;
        s.specular_model = SpecularModel::gl;
        const LitColor gl = light_point(s, m, cs.p, kUp);
        s.specular_model = SpecularModel::course;
        const LitColor course = light_point(s, m, cs.p, kUp);
        // Exactly the specular term differs: emission + (0.1 + 0.2) ambient + 0.8·0.5 diffuse.
        expect_rgba(gl.primary, 0.75f, 0.7f, 0.7f, 1);
        expect_rgba(course.primary, 0.75f, 0.7f, 0.7f, 1);
        expect_rgb(gl.secondary, cs.gl, cs.gl, cs.gl, 1e-5f);
        expect_rgb(course.secondary, cs.course, cs.course, cs.course, 1e-5f);
        // The course model always uses the true view direction.
        s.local_viewer = true;
        expect_rgb(light_point(s, m, cs.p, kUp).secondary, cs.course, cs.course, cs.course, 1e-5f);
    }
}

// The ray tracer's local shading of one point seen from the eye at the origin, without shadows:
// ka·La + Σ [max(<n,l>,0)·kd·L + max(<l,r_v>,0)^s·ks·L] with L and l from the ray tracer's own
// light_incidence (colour × attenuation × spot).
Vec3 ray_tracer_local(const Scene& scene, const Material& mat, const Vec3& p, const Vec3& n) {
    const Vec3 rv = reflect(normalize(p), n);
    Vec3 color = mat.ka * scene.ambient;
    for (const Light& light : scene.lights) {
        Vec3 l;
        double dist;
        const Vec3 L = light_incidence(light, p, l, dist);
        const double ndotl = dot(n, l);
        if (ndotl <= 0) continue;
        color += ndotl * mat.kd * L;
        const double s = dot(l, rv);
        if (s > 0) color += std::pow(s, mat.shininess) * mat.ks * L;
    }
    return color;
}

Vec3f to_f(const Vec3& v) { return {float(v.x), float(v.y), float(v.z)}; }
Vec4f to_f4(const Vec3& v, float w) { return {float(v.x), float(v.y), float(v.z), w}; }

// The mapping of lighting.hpp: light ambient 0, diffuse = specular = colour; material ambient
// ka, diffuse kd, specular ks; model ambient La.
LightParams to_gl(const Light& light, double cutoff_deg) {
    LightParams g;
    g.ambient = {0, 0, 0, 1};
    g.diffuse = g.specular = to_f4(light.color, 1);
    g.constant_attenuation = float(light.att_c);
    g.linear_attenuation = float(light.att_l);
    g.quadratic_attenuation = float(light.att_q);
    if (light.kind == LightKind::directional) {
        g.position = to_f4(-light.direction, 0);
    } else {
        g.position = to_f4(light.position, 1);
    }
    if (light.kind == LightKind::spot) {
        g.spot_direction = to_f(light.direction);
        g.spot_cutoff = float(cutoff_deg);
        g.spot_exponent = float(light.exponent);
    }
    return g;
}

TEST(CourseModel, EqualsTheRayTracersLocalShading) {
    std::mt19937 rng(20240611);
    std::uniform_real_distribution<double> u(0, 1), sym(-1, 1);
    const auto unit = [&] {
        Vec3 v;
        do v = {sym(rng), sym(rng), sym(rng)};
        while (dot(v, v) < 0.01 || dot(v, v) > 1);
        return normalize(v);
    };
    const auto colour = [&] { return Vec3{u(rng), u(rng), u(rng)}; };
    int lit = 0, specular = 0, spot_lit = 0;
    for (int trial = 0; trial < 300; ++trial) {
        SCOPED_TRACE(trial);
        const Vec3 p{3 * sym(rng), 3 * sym(rng), -1 - 9 * u(rng)};
        Vec3 n = unit();
        if (dot(n, p) > 0) n = -n;  // facing the eye, as a front face seen by the ray tracer
        Material mat;
        mat.ka = colour();
        mat.kd = colour();
        mat.ks = colour();
        // Shininess 0, integers up to GL's 128 and fractions (different code paths).
        mat.shininess = trial % 7 == 0   ? 0
                        : trial % 3 == 0 ? std::round(1 + 127 * u(rng))
                                         : 1 + 60 * u(rng);
        Scene scene;
        scene.ambient = colour();
        LightingState s = dark_state();
        s.specular_model = SpecularModel::course;
        s.local_viewer = trial % 2 == 0;
        s.model_ambient = to_f4(scene.ambient, 1);
        const int count = 1 + trial % kMaxLights;
        for (int i = 0; i < count; ++i) {
            Light light;
            light.kind = static_cast<LightKind>(rng() % 3);
            light.color = 2.0 * colour();
            light.position = Vec3{5 * sym(rng), 5 * sym(rng), 5 * sym(rng)};
            light.att_c = 0.5 + u(rng);
            light.att_l = 0.3 * u(rng);
            light.att_q = 0.1 * u(rng);
            double cutoff = 180;
            if (light.kind == LightKind::directional) {
                light.direction = unit();
            } else if (light.kind == LightKind::spot) {
                // Aimed near the point so that the cone test goes both ways.
                light.direction = normalize(normalize(p - light.position) + 0.5 * unit());
                cutoff = 5 + 80 * u(rng);
                light.cutoff_cos = std::cos(cutoff * 3.14159265358979323846 / 180);
                light.exponent = i % 3 == 0 ? 0 : i % 3 == 1 ? std::round(20 * u(rng)) : 20 * u(rng);
            }
            scene.lights.push_back(light);
            s.lights[i] = to_gl(light, cutoff);
            s.enabled[i] = true;

            Vec3 l;
            double dist;
            const Vec3 L = light_incidence(light, p, l, dist);
            if (!(L == Vec3{0}) && dot(n, l) > 0) {
                ++lit;
                if (light.kind == LightKind::spot) ++spot_lit;
                if (dot(l, reflect(normalize(p), n)) > 0) ++specular;
            }
        }
        const Vec3 want = ray_tracer_local(scene, mat, p, n);
        MaterialParams m = black_material();
        m.ambient = to_f4(mat.ka, 1);
        m.diffuse = to_f4(mat.kd, 1);
        m.specular = to_f4(mat.ks, 1);
        m.shininess = float(mat.shininess);
        const LitColor got = light_point(s, m, to_f(p), to_f(n));
        const Vec3f sum = xyz(got.primary) + got.secondary;
        const double tol = 1e-4 * std::max(1.0, max_component(want));
        EXPECT_NEAR(sum.x, want.x, tol);
        EXPECT_NEAR(sum.y, want.y, tol);
        EXPECT_NEAR(sum.z, want.z, tol);
    }
    // The random scenes exercise every term.
    EXPECT_GT(lit, 300);
    EXPECT_GT(spot_lit, 30);
    EXPECT_GT(specular, 150);
}

TEST(LightsReachNothing, TrueAndFalseCases) {
    LightingState s;
    MaterialParams m;  // ambient 0.2, diffuse 0.8, specular (0,0,0,1)
    EXPECT_TRUE(lights_reach_nothing(s, m));  // no light enabled
    s.enabled[0] = true;                       // white diffuse light on a diffuse material
    EXPECT_FALSE(lights_reach_nothing(s, m));
    m.diffuse = {0, 0, 0, 1};  // only the specular light is left, on a black specular material:
    EXPECT_TRUE(lights_reach_nothing(s, m));  // alpha products (1·1) do not count
    m.specular = {0, 0, 0.1f, 1};
    EXPECT_FALSE(lights_reach_nothing(s, m));
    m.specular = {0, 0, 0, 1};
    s.lights[0].ambient = {0, 0.1f, 0, 1};  // light ambient on ambient 0.2
    EXPECT_FALSE(lights_reach_nothing(s, m));
    m.ambient = {0.2f, 0, 0.2f, 1};  // the channels do not meet
    EXPECT_TRUE(lights_reach_nothing(s, m));
    s.enabled[0] = false;
    s.lights[5].diffuse = {1, 1, 1, 1};  // bright but disabled
    m.diffuse = {1, 1, 1, 1};
    EXPECT_TRUE(lights_reach_nothing(s, m));
    s.enabled[5] = true;
    EXPECT_FALSE(lights_reach_nothing(s, m));
}

}  // namespace
}  // namespace imgtool::render::raster
