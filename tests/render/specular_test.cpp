// The Phong specular term max(<l, r_v>, 0)^s·ks·Ls on its own (kd = ka = 0): where the highlight
// of a sphere peaks and how bright it is there, for a directional and for an attenuated point
// light, and how the exponent narrows it. The peak is where the mirror direction of the viewing
// ray, r_v = d − 2<d,n>n, equals the direction to the light l; it is solved here by bisection on
// the sphere's great circle through the viewer and the light (the configuration is symmetric
// about that plane), independently of the renderer.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "render/scene/camera.hpp"
#include "render/ray/plan.hpp"
#include "render/ray/shade.hpp"
#include "render/ray/tracer.hpp"

namespace imgtool::render {
namespace {

constexpr double kShininess = 40;
constexpr double kKs = 0.9;
const Vec3 kEye{0, 0, 5};

// A unit sphere at the origin seen from (0, 0, 5), specular only.
Scene specular_sphere(const Light& light, double shininess = kShininess) {
    Scene s;
    s.camera.eye = kEye;
    s.camera.look_at = {0, 0, 0};
    s.camera.fov_deg = 30;
    s.camera.width = 161;  // odd: the centre column looks along x = 0, the plane of symmetry
    s.camera.height = 161;
    s.ambient = Vec3{0};
    s.background = Vec3{0};
    Material m;
    m.ka = Vec3{0};
    m.kd = Vec3{0};
    m.ks = Vec3{kKs};
    m.shininess = shininess;
    s.materials.push_back(m);
    s.lights.push_back(light);
    s.spheres.push_back({{0, 0, 0}, 1.0, 0});
    return s;
}

// Point of the unit sphere in the y-z plane at polar angle θ from +z.
Vec3 on_circle(double th) { return {0, std::sin(th), std::cos(th)}; }

Vec3 mirror_of_view(const Vec3& p) {
    const Vec3 d = normalize(p - kEye);
    return d - 2 * dot(d, p) * p;  // n = p on the unit sphere
}

// θ in [lo, hi] where the mirror direction at p(θ) points at the light (to_light(p) gives the
// unit direction to it): the signed angle between them in the y-z plane changes sign there.
double solve_peak(const std::function<Vec3(const Vec3&)>& to_light, double lo, double hi) {
    auto g = [&](double th) {
        const Vec3 p = on_circle(th), r = mirror_of_view(p), l = to_light(p);
        return r.z * l.y - r.y * l.z;  // sin of the angle from r to l (both in the y-z plane)
    };
    EXPECT_LT(g(lo) * g(hi), 0) << "no sign change: the bracket misses the peak";
    for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
        const double mid = 0.5 * (lo + hi);
        (g(lo) * g(mid) <= 0 ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
}

// Radiance along the camera ray through p, by the renderer's own trace().
Vec3 trace_towards(const Scene& s, const Vec3& p) {
    SceneIntersector world(s, AccelKind::none);
    const RenderPlan plan = make_plan(s, AccelChoice::none);
    ShadeContext ctx{s, world, plan, 0, 0.01};
    Stats stats;
    Ray r{kEye, normalize(p - kEye), 0, INFINITY};
    return trace(ctx, r, 0, 1, RayKind::primary, stats);
}

// Pixel coordinates (continuous, (0,0) the top-left corner) where the camera of `s` sees p:
// the inverse of CameraModel::ray for this axis-aligned camera (w = −z, u = +x, v = +y).
void project(const Scene& s, const Vec3& p, double& px, double& py) {
    const double half_h = std::tan(s.camera.fov_deg * M_PI / 360);
    const double half_w = half_h * s.camera.width / s.camera.height;
    const double depth = kEye.z - p.z;
    px = (p.x / depth / half_w + 1) * s.camera.width / 2;
    py = (1 - p.y / depth / half_h) * s.camera.height / 2;
}

// What the test knows about the light, independently of light_incidence(): the unit direction
// to it from p, and the radiance arriving at p.
struct LightModel {
    std::function<Vec3(const Vec3&)> dir;
    std::function<double(const Vec3&)> strength;
};

// Renders `s` and checks every pixel against the closed form (ray–sphere by the geometric
// construction, then max(<l, r_v>,0)^s·ks·L where <n, l> > 0, else 0); returns the brightest
// pixel. Tolerance 2e-6: float pixels (relative 6e-8) of values ≤ 1, plus the renderer's
// different but equally exact ray–sphere solution.
void render_and_check(const Scene& s, const LightModel& light, int& best_x, int& best_y, double& best) {
    RenderOptions o;
    o.threads = 2;
    auto r = render(s, o);
    ASSERT_TRUE(r.ok());
    CameraModel cam(s.camera);
    const double shin = s.materials[0].shininess;
    best = -1;
    int highlight = 0;
    for (int y = 0; y < s.camera.height; ++y) {
        for (int x = 0; x < s.camera.width; ++x) {
            const Ray ray = cam.ray(x + 0.5, y + 0.5);
            const Vec3 d = normalize(ray.dir);
            const double tc = dot(-ray.origin, d);  // closest approach to the centre (origin)
            const Vec3 closest = ray.origin + tc * d;
            const double h2 = 1 - dot(closest, closest);
            double expected = 0;
            if (h2 >= 0) {
                const Vec3 p = ray.origin + (tc - std::sqrt(h2)) * d;
                const Vec3 n = normalize(p);
                const Vec3 l = light.dir(p);
                const Vec3 rv = d - 2 * dot(d, n) * n;
                if (dot(n, l) > 0 && dot(l, rv) > 0) expected = std::pow(dot(l, rv), shin) * kKs * light.strength(p);
            }
            const float* px = &r->rgb[3 * (std::size_t(y) * s.camera.width + x)];
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(px[c], expected, 2e-6) << x << "," << y;
            if (expected > 0.01) ++highlight;
            if (px[0] > best) {
                best = px[0];
                best_x = x;
                best_y = y;
            }
        }
    }
    EXPECT_GT(highlight, 10);
}

TEST(Specular, HighlightOfASphereUnderADirectionalLight) {
    // Light travelling along −l, l = (0, 1, 1)/√2: from above and in front. For a viewer at
    // infinity the peak would be at the half vector, θ = 22.5°; from 5 units away the direction
    // to the eye tilts downwards at the highlight, so θ* (solved below) is smaller, about 20°.
    const Vec3 l = normalize(Vec3{0, 1, 1});
    Light L;
    L.kind = LightKind::directional;
    L.direction = -l;
    L.color = Vec3{1};
    const Scene s = specular_sphere(L);
    const double th = solve_peak([&](const Vec3&) { return l; }, 0, M_PI / 4);
    EXPECT_GT(th, 18 * M_PI / 180);
    EXPECT_LT(th, 22.5 * M_PI / 180);
    const Vec3 peak = on_circle(th);

    // Value at the peak: <l, r_v> = 1, so exactly ks·L (<n,l> = cos(45° − θ*) > 0).
    EXPECT_NEAR(trace_towards(s, peak).x, kKs, 1e-9);
    // Off the peak along the circle, (<l, r_v>)^40·ks: turning the normal by α turns r_v by
    // about 2α, so at α = ±5° the value is near cos(10°)^40·ks = 0.54·ks.
    for (double off : {-5.0, -2.0, 2.0, 5.0}) {
        const Vec3 p = on_circle(th + off * M_PI / 180);
        const double c = dot(l, mirror_of_view(p));
        EXPECT_NEAR(trace_towards(s, p).x, std::pow(c, kShininess) * kKs, 1e-9) << off;
        if (std::abs(off) == 5) {
            EXPECT_GT(trace_towards(s, p).x, 0.4 * kKs) << off;
            EXPECT_LT(trace_towards(s, p).x, 0.7 * kKs) << off;
        }
    }

    // Position in the image: the brightest pixel is the one whose centre is nearest the
    // projection of the peak (±1 pixel: the lobe is not symmetric about it).
    int bx = -1, by = -1;
    double best = 0;
    render_and_check(s, {[&](const Vec3&) { return l; }, [](const Vec3&) { return 1.0; }}, bx, by, best);
    double px, py;
    project(s, peak, px, py);
    EXPECT_EQ(bx, 80);  // the plane x = 0
    EXPECT_NEAR(by, std::floor(py), 1) << py;
    EXPECT_LE(best, kKs + 1e-6);
    EXPECT_GT(best, 0.95 * kKs);  // a pixel centre lies within ~1° of r_v's peak
}

TEST(Specular, HighlightOfASphereUnderAnAttenuatedPointLight) {
    // Point light at (0, 3, 3), attenuation 1/(1 + 0.1·d + 0.05·d²). The peak is where r_v
    // points at the light; its value is ks·L0/(1 + 0.1·d + 0.05·d²) with d the distance from
    // the peak to the light.
    const Vec3 pos{0, 3, 3};
    Light L;
    L.kind = LightKind::point;
    L.position = pos;
    L.color = Vec3{2};
    L.att_c = 1;
    L.att_l = 0.1;
    L.att_q = 0.05;
    const Scene s = specular_sphere(L);
    auto to_light = [&](const Vec3& p) { return normalize(pos - p); };
    auto strength = [&](const Vec3& p) {
        const double d = length(pos - p);
        return 2 / (1 + 0.1 * d + 0.05 * d * d);
    };
    const double th = solve_peak(to_light, 0, M_PI / 4);
    const Vec3 peak = on_circle(th);
    EXPECT_NEAR(trace_towards(s, peak).x, kKs * strength(peak), 1e-9);
    // Hand check of the attenuation: d ≈ |(0,3,3) − peak| ≈ 3.24, 2/(1 + 0.324 + 0.525) ≈ 1.08.
    EXPECT_GT(strength(peak), 1.0);
    EXPECT_LT(strength(peak), 1.2);

    int bx = -1, by = -1;
    double best = 0;
    render_and_check(s, {to_light, strength}, bx, by, best);
    double px, py;
    project(s, peak, px, py);
    EXPECT_EQ(bx, 80);
    EXPECT_NEAR(by, std::floor(py), 1) << py;
    EXPECT_LE(best, kKs * strength(peak) * 1.001);
    EXPECT_GT(best, 0.95 * kKs * strength(peak));
}

TEST(Specular, HigherShininessNarrowsTheHighlight) {
    // The set where (<l, r_v>)^s > 1/2 shrinks with s: its pixel count at s = 160 is about a
    // quarter of that at s = 40 (the angular radius scales as 1/√s, the area as 1/s).
    const Vec3 l = normalize(Vec3{0, 1, 1});
    Light L;
    L.kind = LightKind::directional;
    L.direction = -l;
    int count[2] = {0, 0};
    const double shin[2] = {40, 160};
    for (int k = 0; k < 2; ++k) {
        const Scene s = specular_sphere(L, shin[k]);
        RenderOptions o;
        o.threads = 2;
        auto r = render(s, o);
        ASSERT_TRUE(r.ok());
        for (std::size_t i = 0; i < r->rgb.size(); i += 3) count[k] += r->rgb[i] > 0.5 * kKs;
    }
    ASSERT_GT(count[1], 4);
    const double ratio = double(count[0]) / count[1];
    EXPECT_GT(ratio, 3.0) << count[0] << " " << count[1];
    EXPECT_LT(ratio, 5.5) << count[0] << " " << count[1];
}

}  // namespace
}  // namespace imgtool::render
