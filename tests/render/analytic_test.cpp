// Independent references for the ray tracer, next to the golden images (which are only its own
// earlier output) and the diffuse sphere of shade_test.cpp:
//  - HandDerived: a 5×5 render of a plane under a point light, with a small sphere casting a
//    shadow, given as JSON; five pixels are derived by hand below (numbers in the comments).
//  - Analytic.SpotLitPlane: every pixel of a plane under an attenuated spot light against the
//    closed form kd·<n,l>·L0·<d0,d>^n/(c + l·d + q·d²) inside the cone, 0 outside.
#include <gtest/gtest.h>

#include <cmath>

#include "render/scene/camera.hpp"
#include "render/scene/scene_json.hpp"
#include "render/ray/tracer.hpp"

namespace imgtool::render {
namespace {

TEST(HandDerived, PlaneUnderAPointLightWithAShadow) {
    // Camera at (0, 4, 0) looking straight down at the plane y = 0, up = (0, 0, −1), vertical
    // fov 90°, 5×5 pixels. Then w = (0,−1,0), u = w × up = (1, 0, 0), v = u × w = (0, 0, −1):
    // image x runs along +x, image rows (top down) along +z. At distance 4, tan 45° = 1, the
    // image spans [−4, 4]², and pixel centres (i + 0.5) map to −4 + 8·(i + 0.5)/5:
    //   column i → x = −3.2, −1.6, 0, 1.6, 3.2;  row j → z = −3.2, −1.6, 0, 1.6, 3.2.
    // Plane: ka = 0.2, kd = 0.5 under ambient La = 0.5, so the ambient term is 0.1 everywhere.
    // Light: point at (0, 2, 0), colour 1, attenuation [1, 0, 0.25]: att = 1/(1 + d²/4).
    // A point (x, 0, z) sees it at d² = x² + 4 + z² with <n,l> = 2/d, so
    //   I = 0.1 + 0.5·(2/d)·1/(1 + d²/4) = 0.1 + 1/(d·(1 + d²/4)).
    // Sphere, radius 0.3, centred at (1.6, 1, 0): the midpoint of the segment from (3.2, 0, 0)
    // to the light, so pixel (4, 2) is in its shadow. It hides no pixel centre of row 2: the
    // camera rays to (1.6, 0, 0) and (3.2, 0, 0) pass 0.371 and 0.625 from its centre, and the
    // shadow ray of (1.6, 0, 0) passes 0.625 from it.
    const std::string text = R"({
      "camera": {"eye": [0, 4, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 90,
                 "width": 5, "height": 5},
      "ambient": 0.5,
      "materials": {"floor": {"ka": 0.2, "kd": 0.5}},
      "lights": [{"type": "point", "position": [0, 2, 0], "attenuation": [1, 0, 0.25]}],
      "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"},
                  {"type": "sphere", "center": [1.6, 1, 0], "radius": 0.3}]})";
    auto d = parse_scene(text, "hand.json", ".");
    ASSERT_TRUE(d.ok()) << d.error().describe();
    auto s = scene_at_frame(*d, 0);
    ASSERT_TRUE(s.ok());
    RenderOptions o;
    o.threads = 1;
    auto r = render(*s, o);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->width, 5);
    auto at = [&](int col, int row) { return r->rgb[3 * (std::size_t(row) * 5 + col)]; };
    // Tolerance 1e-6: the values are exact up to float rounding of the pixel (6e-8) and the
    // camera's tan(45°) = 1 − 1e-16.
    const double tol = 1e-6;
    // (2, 2) → (0, 0, 0): d = 2, <n,l> = 1, att = 1/2: I = 0.1 + 0.5·1·0.5 = 0.35.
    EXPECT_NEAR(at(2, 2), 0.35, tol);
    // (3, 2) → (1.6, 0, 0): d² = 6.56, d = 2.561250, 1 + d²/4 = 2.64: I = 0.1 + 1/6.761700 = 0.247892.
    EXPECT_NEAR(at(3, 2), 0.247892, tol);
    // (0, 2) → (−3.2, 0, 0): d² = 14.24, d = 3.773592, 1 + d²/4 = 4.56: I = 0.1 + 1/17.207582 = 0.158114.
    EXPECT_NEAR(at(0, 2), 0.158114, tol);
    // (4, 2) → (3.2, 0, 0): the same distance, but the sphere blocks the light: ambient only.
    EXPECT_NEAR(at(4, 2), 0.1, tol);
    // (4, 0) → (3.2, 0, −3.2): d² = 24.48, d = 4.947727, 1 + d²/4 = 7.12: I = 0.1 + 1/35.227814 = 0.128387.
    EXPECT_NEAR(at(4, 0), 0.128387, tol);
    // (1, 3) → (−1.6, 0, 1.6): d² = 9.12, d = 3.019934, 1 + d²/4 = 3.28: I = 0.1 + 1/9.905383 = 0.200955.
    EXPECT_NEAR(at(1, 3), 0.200955, tol);
    // Grey material, white light: the three channels agree.
    for (int i = 0; i < 25; ++i) {
        EXPECT_EQ(r->rgb[3 * i], r->rgb[3 * i + 1]) << i;
        EXPECT_EQ(r->rgb[3 * i], r->rgb[3 * i + 2]) << i;
    }
}

TEST(Analytic, SpotLitPlaneMatchesTheClosedFormPerPixel) {
    // Plane y = 0 (kd colour, no ambient) seen from above, lit by a spot light at S with axis
    // d0, cutoff 25°, exponent 8, attenuation [1, 0.2, 0.1]. For the point p a pixel sees
    // (t = −o.y/dir.y on the plane), l = (S − p)/d, d = |S − p|, and the radiance is
    //   kd·<n, l>·L0·<d0, −l>^8 / (1 + 0.2·d + 0.1·d²)   where <d0, −l> ≥ cos 25°, else 0.
    Scene s;
    s.camera.eye = {0, 4, 0.5};
    s.camera.look_at = {0, 0, 0};
    s.camera.up = {0, 0, -1};
    s.camera.fov_deg = 80;
    s.camera.width = 64;
    s.camera.height = 48;
    s.ambient = Vec3{0};
    Material m;
    m.ka = Vec3{0};
    m.kd = {0.8, 0.6, 0.4};
    s.materials.push_back(m);
    Light L;
    L.kind = LightKind::spot;
    L.position = {0.5, 2, -0.3};
    L.direction = normalize(Vec3{0.2, -1, 0.1});
    L.cutoff_cos = std::cos(25 * M_PI / 180);
    L.exponent = 8;
    L.color = Vec3{1, 0.8, 0.6} * 3.0;
    L.att_c = 1;
    L.att_l = 0.2;
    L.att_q = 0.1;
    s.lights.push_back(L);
    s.planes.push_back({{0, 0, 0}, {0, 1, 0}, 0});
    RenderOptions o;
    o.threads = 2;
    auto r = render(s, o);
    ASSERT_TRUE(r.ok());

    CameraModel cam(s.camera);
    int lit = 0, dark = 0;
    double peak = 0;
    for (int y = 0; y < s.camera.height; ++y) {
        for (int x = 0; x < s.camera.width; ++x) {
            const Ray ray = cam.ray(x + 0.5, y + 0.5);
            ASSERT_LT(ray.dir.y, 0);
            const Vec3 p = ray.origin + (-ray.origin.y / ray.dir.y) * ray.dir;
            const Vec3 to = L.position - p;
            const double dist = length(to);
            const Vec3 l = to / dist;
            const double c = dot(L.direction, -l);
            // Pixels within 1e-9 of the cone's edge could fall either way: none are expected.
            ASSERT_GT(std::abs(c - L.cutoff_cos), 1e-9) << x << "," << y;
            Vec3 expected{0};
            if (c >= L.cutoff_cos) {
                const double att = 1 / (1 + 0.2 * dist + 0.1 * dist * dist);
                expected = m.kd * L.color * (l.y * std::pow(c, 8) * att);  // <n, l> = l.y
                ++lit;
            } else {
                ++dark;
            }
            const float* px = &r->rgb[3 * (std::size_t(y) * s.camera.width + x)];
            // Tolerance 2e-6 on values ≤ 0.6: float rounding of the pixel plus the renderer's
            // own (equally exact) plane intersection.
            for (int k = 0; k < 3; ++k) ASSERT_NEAR(px[k], expected[k], 2e-6) << x << "," << y << " c " << k;
            peak = std::max(peak, expected.x);
        }
    }
    // The cone covers part of the view, not all of it, and the light really reaches the plane.
    EXPECT_GT(lit, 100);  // 151 of 3072 pixels
    EXPECT_GT(dark, 2000);
    EXPECT_GT(peak, 0.2);
}

}  // namespace
}  // namespace imgtool::render
