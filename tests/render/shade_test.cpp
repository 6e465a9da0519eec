// Shading formulas: Snell's law and total internal reflection, the spot light cone and its
// exponent, distance attenuation, and an analytic render: a diffuse sphere under a
// directional light has shade kd·L·max(<n,l>,0) at every pixel, computed here independently.
#include <gtest/gtest.h>

#include <cmath>

#include "render/scene/camera.hpp"
#include "render/ray/shade.hpp"
#include "render/ray/tracer.hpp"

namespace imgtool::render {
namespace {

TEST(Snell, RefractionAngleFollowsSnellsLaw) {
    const double n1 = 1.0, n2 = 1.5;
    for (double deg : {0.0, 10.0, 30.0, 60.0, 89.0}) {
        const double th = deg * M_PI / 180;
        Vec3 d{std::sin(th), -std::cos(th), 0};
        Vec3 t;
        ASSERT_TRUE(refract(d, {0, 1, 0}, n1 / n2, t));
        const double sin_t = t.x;  // |t| = 1, normal along y
        EXPECT_NEAR(n1 * std::sin(th), n2 * sin_t, 1e-12) << deg;
        EXPECT_NEAR(length(t), 1, 1e-12);
        EXPECT_LT(t.y, 0);  // continues into the lower medium
    }
}

TEST(Snell, TotalInternalReflectionBeyondTheCriticalAngle) {
    // Glass to air: critical angle asin(1/1.5) = 41.81°.
    const double crit = std::asin(1 / 1.5) * 180 / M_PI;
    Vec3 t;
    for (double deg : {crit + 0.05, 50.0, 80.0}) {
        const double th = deg * M_PI / 180;
        EXPECT_FALSE(refract({std::sin(th), -std::cos(th), 0}, {0, 1, 0}, 1.5, t)) << deg;
    }
    for (double deg : {0.0, 30.0, crit - 0.05}) {
        const double th = deg * M_PI / 180;
        EXPECT_TRUE(refract({std::sin(th), -std::cos(th), 0}, {0, 1, 0}, 1.5, t)) << deg;
    }
}

TEST(SpotLight, ConeCutoffAndExponent) {
    Light s;
    s.kind = LightKind::spot;
    s.position = {0, 10, 0};
    s.direction = {0, -1, 0};
    s.cutoff_cos = std::cos(30 * M_PI / 180);
    s.exponent = 4;
    s.color = Vec3{2};
    Vec3 l;
    double dist;
    // On the axis: <d0,d> = 1, full L0.
    EXPECT_NEAR(light_incidence(s, {0, 0, 0}, l, dist).x, 2.0, 1e-12);
    EXPECT_NEAR(dist, 10, 1e-12);
    // 20° off axis: cos(20°)^4 · L0.
    Vec3 p20{10 * std::tan(20 * M_PI / 180), 0, 0};
    EXPECT_NEAR(light_incidence(s, p20, l, dist).x, 2 * std::pow(std::cos(20 * M_PI / 180), 4), 1e-12);
    // Just outside the 30° cone: dark.
    Vec3 p31{10 * std::tan(31 * M_PI / 180), 0, 0};
    EXPECT_EQ(light_incidence(s, p31, l, dist), Vec3{0});
    Vec3 p29{10 * std::tan(29 * M_PI / 180), 0, 0};
    EXPECT_GT(light_incidence(s, p29, l, dist).x, 0);
}

TEST(PointLight, Attenuation) {
    Light p;
    p.position = {0, 0, 0};
    p.att_c = 1;
    p.att_l = 0.5;
    p.att_q = 0.25;
    Vec3 l;
    double dist;
    EXPECT_NEAR(light_incidence(p, {4, 0, 0}, l, dist).x, 1 / (1 + 0.5 * 4 + 0.25 * 16), 1e-15);
    EXPECT_NEAR(l.x, -1, 1e-15);
}

TEST(Analytic, DiffuseSphereUnderDirectionalLight) {
    Scene s;
    s.camera.eye = {0, 0, 5};
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_deg = 30;
    s.camera.width = 48;
    s.camera.height = 40;
    s.ambient = Vec3{0};
    s.background = Vec3{0};
    Material m;
    m.ka = Vec3{0};
    m.kd = {0.8, 0.5, 0.25};
    m.ks = Vec3{0};
    s.materials.push_back(m);
    Light L;
    L.kind = LightKind::directional;
    L.direction = normalize(Vec3{-1, -1, -1});
    L.color = {1, 1, 1};
    s.lights.push_back(L);
    const Vec3 C{0.1, -0.05, 0};
    const double R = 1.0;
    s.spheres.push_back({C, R, 0});
    RenderOptions o;
    o.threads = 2;
    auto r = render(s, o);
    ASSERT_TRUE(r.ok());
    CameraModel cam(s.camera);
    int lit = 0, dark = 0;
    for (int y = 0; y < s.camera.height; ++y) {
        for (int x = 0; x < s.camera.width; ++x) {
            Ray ray = cam.ray(x + 0.5, y + 0.5);
            // Geometric solution: the closest approach of the ray to C, then back along it.
            Vec3 d = normalize(ray.dir);
            double tc = dot(C - ray.origin, d);
            Vec3 closest = ray.origin + tc * d;
            double h2 = R * R - dot(closest - C, closest - C);
            Vec3 expected{0};
            if (h2 >= 0) {
                Vec3 p = ray.origin + (tc - std::sqrt(h2)) * d;
                Vec3 n = normalize(p - C);
                double ndotl = std::max(0.0, dot(n, -L.direction));
                expected = m.kd * ndotl;
                (ndotl > 0 ? lit : dark)++;
            }
            const float* px = &r->rgb[3 * (std::size_t(y) * s.camera.width + x)];
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(px[c], expected[c], 2e-6) << x << "," << y;
        }
    }
    EXPECT_GT(lit, 200);
    EXPECT_GT(dark, 20);
    // One directional light, a single convex object: the plan skips shadow rays.
    EXPECT_EQ(r->stats.shadow_rays, 0u);
    EXPECT_FALSE(r->plan.shadows);
}

TEST(Camera, CentreRayLooksAtTheTargetAndEdgesSpanTheFieldOfView) {
    Camera c;
    c.eye = {1, 2, 3};
    c.look_at = {1, 2, -7};
    c.fov_deg = 60;
    c.width = 200;
    c.height = 100;
    CameraModel cam(c);
    Ray mid = cam.ray(100, 50);
    EXPECT_NEAR(mid.dir.z, -1, 1e-12);
    Ray top = cam.ray(100, 0);
    EXPECT_NEAR(std::atan2(top.dir.y, -top.dir.z) * 180 / M_PI, 30, 1e-9);
    Ray right = cam.ray(200, 50);
    EXPECT_NEAR(right.dir.x / -right.dir.z, 2 * std::tan(30 * M_PI / 180), 1e-9);
}

TEST(Camera, ThinLensRaysMeetOnTheFocalPlane) {
    Camera c;
    c.eye = {0, 0, 0};
    c.look_at = {0, 0, -1};
    c.aperture = 0.5;
    c.focal_distance = 4;
    CameraModel cam(c);
    Ray a = cam.ray(30, 70, 0.1, 0.9), b = cam.ray(30, 70, 0.8, 0.2);
    EXPECT_GT(length(a.origin - b.origin), 0.1);
    Vec3 pa = a.at((-4 - a.origin.z) / a.dir.z), pb = b.at((-4 - b.origin.z) / b.dir.z);
    EXPECT_NEAR(length(pa - pb), 0, 1e-12);
}

}  // namespace
}  // namespace imgtool::render
