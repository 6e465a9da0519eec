// The scene simulation (render/scene/simulation.hpp) against closed forms: the integrators'
// error orders on a projectile (with and without drag) and a harmonic spring, the spring's energy
// (explicit Euler gains (1 + ω²dt²) per step, symplectic Euler stays in its band, RK4 loses
// ~(ωdt)⁶/72 per step), contacts (a dropped ball rises to e²·h and never ends below the plane;
// collisions conserve momentum and give −e times the approach speed), determinism and the cost
// of frames in order, the "simulation" block's errors with their JSON paths, and
// data/scenes/bounce.json in both renderers.
#include <gtest/gtest.h>

#include <cmath>

#include "render/raster/scene_renderer.hpp"
#include "render/ray/tracer.hpp"
#include "render/scene/scene_json.hpp"
#include "render/scene/simulation.hpp"
#include "test_util.hpp"

namespace imgtool::render {
namespace {

using sim::Integrator;
constexpr Integrator kAll[] = {Integrator::euler, Integrator::symplectic, Integrator::rk4};

sim::Params one_body(Integrator integrator, double dt, Vec3 x0, Vec3 v0, Vec3 gravity) {
    sim::Params p;
    p.integrator = integrator;
    p.dt = dt;
    p.gravity = gravity;
    p.bodies.push_back({x0, v0, 1, 0.1, 1});
    return p;
}

// x after n steps.
Vec3 run(const sim::Params& p, std::int64_t n) {
    sim::State s = sim::initial_state(p);
    sim::Stepper stepper(p);
    for (std::int64_t k = 0; k < n; ++k) stepper.step(s);
    return s.x[0];
}

const Vec3 kG{0, -9.81, 0}, kV0{3, 10, 0};

// Projectile, x(t) = v0·t + ½·g·t². Explicit Euler gives x_n = v0·t + g·dt²·n(n − 1)/2, symplectic
// Euler g·dt²·n(n + 1)/2: both are off by exactly ½·|g|·t·dt, so halving dt halves the error.
// RK4 is exact for a trajectory quadratic in t (its error is rounding).
TEST(Simulation, ProjectileErrorIsFirstOrderForBothEulersAndZeroForRk4) {
    const double t_end = 1;
    for (Integrator in : {Integrator::euler, Integrator::symplectic}) {
        double previous = 0;
        for (double dt : {0.01, 0.005, 0.0025}) {
            const auto n = std::int64_t(std::llround(t_end / dt));
            const double t = double(n) * dt;
            const Vec3 exact = kV0 * t + kG * (0.5 * t * t);
            const Vec3 x = run(one_body(in, dt, Vec3(0), kV0, kG), n);
            const double err = length(x - exact);
            EXPECT_NEAR(err, 0.5 * 9.81 * t * dt, 1e-10) << sim::to_string(in) << " dt " << dt;
            // Explicit Euler moves with the old (slower) velocity and stays above the parabola,
            // symplectic Euler with the new one and falls below it.
            EXPECT_EQ(x.y > exact.y, in == Integrator::euler) << sim::to_string(in);
            if (previous > 0) {
                EXPECT_GT(previous / err, 1.98) << sim::to_string(in) << " dt " << dt;
                EXPECT_LT(previous / err, 2.02) << sim::to_string(in) << " dt " << dt;
            }
            previous = err;
        }
    }
    for (double dt : {0.1, 0.01}) {
        const auto n = std::int64_t(std::llround(t_end / dt));
        const double t = double(n) * dt;
        EXPECT_LT(length(run(one_body(Integrator::rk4, dt, Vec3(0), kV0, kG), n) - (kV0 * t + kG * (0.5 * t * t))),
                  1e-12);
    }
}

// With linear drag F = −c·v (m = 1, k = c/m), v(t) = v∞ + (v0 − v∞)·e^(−kt), v∞ = g/k, and
// x(t) = v∞·t + (v0 − v∞)·(1 − e^(−kt))/k: not a polynomial, so RK4 shows its fourth order
// (halving dt divides the error by 16) and the Eulers their first.
TEST(Simulation, ProjectileWithDragShowsFirstAndFourthOrder) {
    const double c = 0.5, t_end = 2;
    auto exact = [&](double t) {
        const Vec3 v_inf = kG / c;
        return v_inf * t + (kV0 - v_inf) * ((1 - std::exp(-c * t)) / c);
    };
    auto error = [&](Integrator in, double dt) {
        sim::Params p = one_body(in, dt, Vec3(0), kV0, kG);
        p.drag = c;
        const auto n = std::int64_t(std::llround(t_end / dt));
        return length(run(p, n) - exact(double(n) * dt));
    };
    for (Integrator in : {Integrator::euler, Integrator::symplectic}) {
        const double ratio = error(in, 0.01) / error(in, 0.005);
        EXPECT_GT(ratio, 1.9) << sim::to_string(in);
        EXPECT_LT(ratio, 2.1) << sim::to_string(in);
    }
    for (double dt : {0.2, 0.1}) {
        const double ratio = error(Integrator::rk4, dt) / error(Integrator::rk4, dt / 2);
        EXPECT_GT(ratio, 14.5) << "dt " << dt;
        EXPECT_LT(ratio, 17.5) << "dt " << dt;
    }
    EXPECT_LT(error(Integrator::rk4, 0.05), 1e-6);
}

// A mass on a spring: m = k = 1 (ω = 1), rest length 0 from a fixed point at the origin,
// released at A = 1 with no gravity: x(t) = cos t, E = ½.
sim::Params spring(Integrator integrator, double dt) {
    sim::Params p = one_body(integrator, dt, Vec3(1, 0, 0), Vec3(0), Vec3(0));
    sim::Spring s;
    s.a.body = 0;
    s.b.anchor = Vec3(0);
    s.stiffness = 1;
    p.springs.push_back(s);
    return p;
}

TEST(Simulation, SpringPositionErrorOrders) {
    auto error = [](Integrator in, double dt) {
        const auto n = std::int64_t(std::llround(5 / dt));
        return std::abs(run(spring(in, dt), n).x - std::cos(double(n) * dt));
    };
    for (Integrator in : {Integrator::euler, Integrator::symplectic}) {
        const double ratio = error(in, 0.002) / error(in, 0.001);
        EXPECT_GT(ratio, 1.9) << sim::to_string(in);
        EXPECT_LT(ratio, 2.1) << sim::to_string(in);
    }
    const double ratio = error(Integrator::rk4, 0.1) / error(Integrator::rk4, 0.05);
    EXPECT_GT(ratio, 14.5);
    EXPECT_LT(ratio, 17.5);
}

// The energy over 10⁴ steps of dt = 0.01 (16 periods), each integrator against its closed form:
// explicit Euler maps x² + v² to (1 + dt²)(x² + v²) every step (it grows without bound:
// ×e ≈ 2.718 here); symplectic Euler keeps x² + v² − dt·x·v exactly, so E/E0 = 1 + dt·x·v/…
// stays within the band |E − E0|/E0 ≤ dt/(2 − dt) for all time and reaches it; RK4's
// amplification |R(i·dt)|² = 1 − dt⁶/72 + O(dt⁸) loses about n·dt⁶/72 = 1.4e−10.
TEST(Simulation, StressSpringEnergyEulerGrowsSymplecticStaysInItsBandRk4SlowlyLoses) {
    const double dt = 0.01;
    const int n = 10000;
    for (Integrator in : kAll) {
        const sim::Params p = spring(in, dt);
        sim::State s = sim::initial_state(p);
        sim::Stepper stepper(p);
        const double e0 = sim::energy(p, s);
        ASSERT_DOUBLE_EQ(e0, 0.5);
        double previous = e0, band = 0, band_last = 0;
        bool monotone = true;
        for (int k = 1; k <= n; ++k) {
            stepper.step(s);
            const double e = sim::energy(p, s);
            monotone = monotone && e > previous;
            previous = e;
            const double rel = std::abs(e - e0) / e0;
            band = std::max(band, rel);
            if (k > n - 1000) band_last = std::max(band_last, rel);
        }
        const double drift = (previous - e0) / e0;
        switch (in) {
            case Integrator::euler:
                EXPECT_TRUE(monotone);
                EXPECT_NEAR(drift + 1, std::pow(1 + dt * dt, n), 1e-9 * std::pow(1 + dt * dt, n));
                EXPECT_GT(drift, 1.7);
                break;
            case Integrator::symplectic:
                EXPECT_LE(band, dt / (2 - dt) * (1 + 1e-9));
                EXPECT_GE(band, 0.99 * dt / (2 - dt));  // the band is met, not only a bound
                EXPECT_GE(band_last, 0.99 * dt / (2 - dt));  // still the same band at the end
                break;
            case Integrator::rk4:
                EXPECT_LT(drift, 0);  // dissipative
                EXPECT_NEAR(-drift, n * std::pow(dt, 6) / 72, 0.05 * n * std::pow(dt, 6) / 72);
                EXPECT_LT(band, 1e-9);
                break;
        }
    }
}

// A ball of radius 0.5 dropped from 1 m above a floor (e = 0.8) bounces to e²·h = 0.64 m, then
// e⁴·h, and after every step its lowest point is on or above the floor.
TEST(Simulation, DroppedBallBouncesToRestitutionSquaredTimesHeightAndNeverSinks) {
    const double h = 1, r = 0.5, e = 0.8;
    for (Integrator in : kAll) {
        sim::Params p = one_body(in, 0.0005, Vec3(0, r + h, 0), Vec3(0), kG);
        p.bodies[0].radius = r;
        p.bodies[0].restitution = e;
        p.planes.push_back({Vec3(0), Vec3(0, 1, 0)});
        sim::State s = sim::initial_state(p);
        sim::Stepper stepper(p);
        std::vector<double> apex;  // highest gap after each bounce
        bool rising = false;
        double lowest = INFINITY;
        for (int k = 0; k < 8000 && !(apex.size() == 2 && !rising); ++k) {
            const double vy = s.v[0].y;
            stepper.step(s);
            const double gap = s.x[0].y - r;
            lowest = std::min(lowest, gap);
            if (vy <= 0 && s.v[0].y > 0) {  // bounced
                rising = true;
                apex.push_back(gap);
            }
            if (rising) apex.back() = std::max(apex.back(), gap);
            if (rising && s.v[0].y < 0) rising = false;
        }
        ASSERT_EQ(apex.size(), 2u) << sim::to_string(in);
        ASSERT_FALSE(rising) << "the second apex was passed";
        EXPECT_NEAR(apex[0], e * e * h, 0.01 * e * e * h) << sim::to_string(in);
        EXPECT_NEAR(apex[1], std::pow(e, 4) * h, 0.02 * std::pow(e, 4) * h) << sim::to_string(in);
        EXPECT_GE(lowest, -1e-12) << sim::to_string(in);
    }
}

sim::Params two_balls(Integrator in) {
    sim::Params p;
    p.integrator = in;
    p.dt = 0.001;
    p.gravity = Vec3(0);
    p.bodies.push_back({Vec3(-1, 0, 0), Vec3(2, 0.3, 0), 1, 0.5, 0.6});
    p.bodies.push_back({Vec3(1, 0.2, 0.1), Vec3(-1, 0, 0.2), 3, 0.5, 0.9});
    return p;
}

TEST(Simulation, SphereCollisionsConserveMomentum) {
    for (Integrator in : kAll) {
        const sim::Params p = two_balls(in);
        sim::State s = sim::initial_state(p);
        const Vec3 before = sim::momentum(p, s);
        const double energy_before = sim::energy(p, s);
        sim::Stepper stepper(p);
        for (int k = 0; k < 2000; ++k) stepper.step(s);
        const Vec3 after = sim::momentum(p, s);
        EXPECT_LT(length(after - before), 1e-12 * length(before)) << sim::to_string(in);
        EXPECT_FALSE(s.v[0] == p.bodies[0].velocity) << "they collided";
        EXPECT_LT(sim::energy(p, s), energy_before) << "e < 1 dissipates";
        EXPECT_GE(length(s.x[1] - s.x[0]), 1 - 1e-12) << "apart again";
    }
}

// One contact by hand: overlapping, approaching spheres are moved apart to touching, the centre of
// mass stays, the normal relative velocity becomes −e (= the smaller restitution) times what it
// was, the tangential one is kept; equal masses with e = 1 head-on exchange their velocities.
TEST(Simulation, OneContactGivesMinusETimesTheApproachSpeed) {
    sim::Params p = two_balls(Integrator::symplectic);
    sim::State s;
    s.x = {Vec3(0, 0, 0), Vec3(0.8, 0.3, 0)};
    s.v = {Vec3(1, 0.5, 0), Vec3(-1, 0, 0.4)};
    const Vec3 n = normalize(s.x[1] - s.x[0]);
    const Vec3 centre = (s.x[0] * 1 + s.x[1] * 3) / 4;
    const Vec3 rel = s.v[1] - s.v[0];
    sim::Stepper(p).resolve_contacts(s);
    const Vec3 rel_after = s.v[1] - s.v[0];
    EXPECT_NEAR(length(s.x[1] - s.x[0]), 1.0, 1e-12);
    EXPECT_LT(length((s.x[0] * 1 + s.x[1] * 3) / 4 - centre), 1e-12);
    EXPECT_NEAR(dot(rel_after, n), -0.6 * dot(rel, n), 1e-12);
    EXPECT_LT(length((rel_after - n * dot(rel_after, n)) - (rel - n * dot(rel, n))), 1e-12);

    p.bodies[0].mass = p.bodies[1].mass = 2;
    p.bodies[0].restitution = p.bodies[1].restitution = 1;
    s.x = {Vec3(0, 0, 0), Vec3(0.9, 0, 0)};
    s.v = {Vec3(1, 0, 0), Vec3(-0.5, 0, 0)};
    sim::Stepper(p).resolve_contacts(s);
    EXPECT_NEAR(s.v[0].x, -0.5, 1e-15);
    EXPECT_NEAR(s.v[1].x, 1.0, 1e-15);
}

SceneDesc load_desc(const std::string& file) {
    auto d = load_scene(test::repo_path(file).string());
    EXPECT_TRUE(d.ok()) << d.error().describe();
    return std::move(*d);
}

TEST(Simulation, FramesAreDeterministicInAnyOrderAndInOrderCostTheStepsOnce) {
    const SceneDesc fresh = load_desc("data/scenes/bounce.json");
    ASSERT_TRUE(fresh.simulation);
    const std::vector<Vec3> f30 = fresh.simulation->positions_at_frame(30);
    EXPECT_EQ(fresh.simulation->positions_at_frame(30), f30);  // the same frame twice

    // In order: every step once (the checkpoints carry the state on from frame to frame).
    const SceneDesc in_order = load_desc("data/scenes/bounce.json");
    for (int f = 0; f < in_order.frames; ++f) (void)in_order.simulation->positions_at_frame(f);
    EXPECT_EQ(in_order.simulation->steps_integrated(), in_order.simulation->total_steps());
    EXPECT_EQ(in_order.simulation->positions_at_frame(30), f30);

    // Backwards and scattered: the same positions.
    const SceneDesc backwards = load_desc("data/scenes/bounce.json");
    for (int f = backwards.frames - 1; f > 30; --f) (void)backwards.simulation->positions_at_frame(f);
    EXPECT_EQ(backwards.simulation->positions_at_frame(30), f30);
    const SceneDesc scattered = load_desc("data/scenes/bounce.json");
    for (int f : {70, 3, 55, 12, 31, 29, 74, 0}) (void)scattered.simulation->positions_at_frame(f);
    EXPECT_EQ(scattered.simulation->positions_at_frame(30), f30);

    // Between frames (motion-blur shutter times): on the segment between the two steps around.
    const std::vector<Vec3> a = fresh.simulation->state_at_step(600).x,
                            b = fresh.simulation->state_at_step(601).x;
    EXPECT_EQ(fresh.simulation->positions_at_frame(30), a);  // 30 / 25 fps / 0.002 s = step 600
    const std::vector<Vec3> mid = fresh.simulation->positions_at_frame(30 + 0.5 / 20);
    for (std::size_t i = 0; i < mid.size(); ++i) EXPECT_LT(length(mid[i] - lerp(a[i], b[i], 0.5)), 1e-12);

    // Outside the animation: clamped like keyframes.
    EXPECT_EQ(fresh.simulation->positions_at_frame(-5), fresh.simulation->positions_at_frame(0));
    EXPECT_EQ(fresh.simulation->positions_at_frame(1000), fresh.simulation->positions_at_frame(fresh.frames - 1));
}

TEST(Simulation, BounceSceneMovesItsSpheresInTheFlattenedFrames) {
    const SceneDesc d = load_desc("data/scenes/bounce.json");
    auto f0 = scene_at_frame(d, 0), f30 = scene_at_frame(d, 30);
    ASSERT_TRUE(f0.ok() && f30.ok());
    ASSERT_EQ(f0->spheres.size(), 5u);
    ASSERT_EQ(f30->spheres.size(), 5u);
    const std::vector<Vec3> x30 = d.simulation->positions_at_frame(30);
    int moved = 0;
    for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(f30->spheres[i].center, x30[i]);
        EXPECT_EQ(f0->spheres[i].center, d.simulation->params().bodies[i].position);
        EXPECT_EQ(f30->spheres[i].radius, f0->spheres[i].radius);
        moved += length(f30->spheres[i].center - f0->spheres[i].center) > 0.1;
        EXPECT_GE(f30->spheres[i].center.y - f30->spheres[i].radius, -1e-9) << "above the floor";
    }
    EXPECT_EQ(moved, 5);
    // The spring pair (green, yellow: bodies 2 and 3) is still within a few rest lengths.
    EXPECT_LT(length(x30[2] - x30[3]), 3 * 1.4);
}

double mean_abs_difference(const std::vector<float>& a, const std::vector<float>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += std::abs(a[i] - b[i]);
    return s / double(a.size());
}

TEST(Simulation, BothRenderersDrawTheSimulatedFrames) {
    const SceneDesc d = load_desc("data/scenes/bounce.json");
    auto f0 = scene_at_frame(d, 0), f30 = scene_at_frame(d, 30);
    ASSERT_TRUE(f0.ok() && f30.ok());
    RenderOptions ro;
    ro.width = 64;
    ro.height = 48;
    ro.threads = 2;
    auto ray0 = render(*f0, ro), ray30 = render(*f30, ro);
    ASSERT_TRUE(ray0.ok() && ray30.ok());
    EXPECT_GT(mean_abs_difference(ray0->rgb, ray30->rgb), 0.01);
    raster::SceneRasterOptions so;
    so.width = 64;
    so.height = 48;
    so.threads = 2;
    auto ras0 = raster::render_scene_raster(*f0, so), ras30 = raster::render_scene_raster(*f30, so);
    ASSERT_TRUE(ras0.ok() && ras30.ok());
    EXPECT_GT(mean_abs_difference(ras0->rgb, ras30->rgb), 0.01);
}

// ---- the "simulation" block's errors ----

// A floor, a ball (objects[1], "ball"), a second ball and a box; `sim` is the block.
std::string scene_with(const std::string& sim, const std::string& extra_objects = "") {
    return R"({"camera": {"eye": [0,1,5], "look_at": [0,0,0]}, "frames": 10, "objects": [
        {"type": "plane", "name": "floor", "normal": [0,1,0]},
        {"type": "sphere", "name": "ball", "center": [0,1,0], "radius": 0.5},
        {"type": "sphere", "center": [2,1,0], "radius": 0.5},
        {"type": "box", "min": [3,0,0], "max": [4,1,1]})" +
           extra_objects + R"(], "simulation": )" + sim + "}";
}

std::string error_of(const std::string& text) {
    auto r = parse_scene(text, "t.json", ".");
    if (r.ok()) return "<parsed>";
    return r.error().message;
}

TEST(SimulationJson, ValidBlocksParse) {
    auto r = parse_scene(scene_with(R"({"integrator": "rk4", "dt": 0.01, "fps": 10, "gravity": [0,-1,0],
        "drag": 0.1, "restitution": 0.5, "sphere_collisions": false,
        "bodies": [{"object": "ball", "mass": 2, "velocity": [1,0,0], "restitution": 0.9}, {"object": 2}],
        "springs": [{"a": "ball", "b": [0,3,0], "k": 10, "damping": 0.5}, {"a": 1, "b": 2, "k": 5, "rest_length": 1}],
        "planes": ["floor", {"point": [-5,0,0], "normal": [1,0,0]}]})"),
                         "t.json", ".");
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const sim::Params& p = r->simulation->params();
    EXPECT_EQ(p.integrator, Integrator::rk4);
    EXPECT_EQ(p.bodies.size(), 2u);
    EXPECT_EQ(p.bodies[0].mass, 2);
    EXPECT_EQ(p.bodies[1].restitution, 0.5);  // the block's default
    EXPECT_EQ(p.springs[0].rest_length, length(Vec3(0, 1, 0) - Vec3(0, 3, 0)));  // as placed
    EXPECT_EQ(p.springs[1].a.body, 0);
    EXPECT_EQ(p.springs[1].b.body, 1);
    EXPECT_EQ(p.planes.size(), 2u);
    EXPECT_EQ(r->simulation->end_time(), 0.9);
    // Without "planes" every top-level plane object collides, with its transform applied.
    auto t = parse_scene(scene_with(R"({"bodies": [{"object": 1}]})",
                                    R"(, {"type": "plane", "normal": [0,0,1], "transform": [{"translate": [0,0,-3]}]})"),
                         "t.json", ".");
    ASSERT_TRUE(t.ok()) << t.error().describe();
    ASSERT_EQ(t->simulation->params().planes.size(), 2u);
    EXPECT_EQ(t->simulation->params().planes[1].point, Vec3(0, 0, -3));
    EXPECT_EQ(t->simulation->params().integrator, Integrator::symplectic);  // the default
}

TEST(SimulationJson, ErrorsNameTheirPath) {
    const std::pair<const char*, const char*> cases[] = {
        {R"(3)", "scene.simulation: expected an object"},
        {R"({"bodies": [{"object": 1}], "gravty": [0,-9.81,0]})", "scene.simulation.gravty: unknown key"},
        {R"({"bodies": [{"object": 1}], "integrator": "verlet"})",
         "scene.simulation.integrator: expected \"euler\", \"symplectic\" or \"rk4\""},
        {R"({"bodies": [{"object": 1}], "dt": 0})", "scene.simulation.dt: must be in [1e-6, 1]"},
        {R"({"bodies": [{"object": 1}], "fps": "fast"})", "scene.simulation.fps: expected a number"},
        {R"({"bodies": [{"object": 1}], "gravity": [0,-9.81]})", "scene.simulation.gravity: expected an array of 3 numbers"},
        {R"({"bodies": [{"object": 1}], "restitution": 1.5})", "scene.simulation.restitution: must be in [0, 1]"},
        {R"({"bodies": [{"object": 1}], "sphere_collisions": 1})", "scene.simulation.sphere_collisions: expected true or false"},
        {R"({"dt": 0.01})", "scene.simulation.bodies: missing"},
        {R"({"bodies": []})", "scene.simulation.bodies: expected a non-empty array of bodies"},
        {R"({"bodies": [{"object": 9}]})", "scene.simulation.bodies[0].object: expected an integer in 0..3"},
        {R"({"bodies": [{"object": "ghost"}]})", "scene.simulation.bodies[0].object: no top-level object is named \"ghost\""},
        {R"({"bodies": [{"object": [1]}]})",
         "scene.simulation.bodies[0].object: expected an index into scene.objects or an object's \"name\""},
        {R"({"bodies": [{"object": "floor"}]})", "scene.simulation.bodies[0].object: objects[0] is a plane, not a sphere"},
        {R"({"bodies": [{"object": 3}]})", "scene.simulation.bodies[0].object: objects[3] is a box, not a sphere"},
        {R"({"bodies": [{"object": 1}, {"object": "ball"}]})",
         "scene.simulation.bodies[1].object: objects[1] is already bodies[0]"},
        {R"({"bodies": [{"mass": 1}]})", "scene.simulation.bodies[0].object: missing"},
        {R"({"bodies": [{"object": 1, "mass": 0}]})", "scene.simulation.bodies[0].mass: must be in [1e-6, 1e9]"},
        {R"({"bodies": [{"object": 1, "velocity": [1,2,"x"]}]})", "scene.simulation.bodies[0].velocity[2]: expected a number"},
        {R"({"bodies": [{"object": 1, "spin": 1}]})", "scene.simulation.bodies[0].spin: unknown key"},
        {R"({"bodies": [{"object": 1}], "springs": [{"a": 1, "b": [0,2,0]}]})", "scene.simulation.springs[0].k: missing"},
        {R"({"bodies": [{"object": 1}], "springs": [{"a": 1, "k": 1}]})",
         "scene.simulation.springs[0].b: missing (a body's object, or a fixed point [x, y, z])"},
        {R"({"bodies": [{"object": 1}], "springs": [{"a": 1, "b": 2, "k": 1}]})",
         "scene.simulation.springs[0].b: objects[2] is not one of scene.simulation.bodies"},
        {R"({"bodies": [{"object": 1}], "springs": [{"a": [0,0,0], "b": [0,2,0], "k": 1}]})",
         "scene.simulation.springs[0]: both ends are fixed points (a spring needs a body)"},
        {R"({"bodies": [{"object": 1}], "springs": [{"a": 1, "b": "ball", "k": 1}]})",
         "scene.simulation.springs[0]: both ends are the same body"},
        {R"({"bodies": [{"object": 1}], "springs": [{"a": 1, "b": [0,2,0], "k": -1}]})",
         "scene.simulation.springs[0].k: must be in [0, 1e9]"},
        {R"({"bodies": [{"object": 1}], "springs": [{"a": 1, "b": [0,2,0], "k": 1, "rest_length": -1}]})",
         "scene.simulation.springs[0].rest_length: must be in [0, 1e12]"},
        {R"({"bodies": [{"object": 1}], "planes": "floor"})", "scene.simulation.planes: expected an array"},
        {R"({"bodies": [{"object": 1}], "planes": [[0,1,0]]})",
         "scene.simulation.planes[0]: expected a plane object (index or name) or {\"point\", \"normal\"}"},
        {R"({"bodies": [1]})", "scene.simulation.bodies[0]: expected an object"},
        {R"({"bodies": [{"object": 1}], "planes": ["ball"]})",
         "scene.simulation.planes[0]: objects[1] is a sphere, not a plane"},
        {R"({"bodies": [{"object": 1}], "planes": [{"normal": [0,0,0]}]})", "scene.simulation.planes[0].normal: zero vector"},
        {R"({"bodies": [{"object": 1}], "planes": [{"point": [0,0,0]}]})", "scene.simulation.planes[0].normal: missing"},
        {R"({"bodies": [{"object": 1}], "planes": [{"point": [0,5,0], "normal": [0,1,0]}]})",
         "scene.simulation.bodies[0]: starts behind the collision plane scene.simulation.planes[0] (its centre is on the "
         "solid side)"},
    };
    for (const auto& [sim, expected] : cases) EXPECT_EQ(error_of(scene_with(sim)), expected) << sim;

    // Object keys: "name" on spheres and planes only, unique.
    EXPECT_EQ(error_of(scene_with(R"({"bodies": [{"object": 1}]})", R"(, {"type": "sphere", "name": "ball", "center": [5,1,0], "radius": 1})")),
              "scene.objects[4].name: \"ball\" is already the name of scene.objects[1]");
    EXPECT_EQ(error_of(scene_with(R"({"bodies": [{"object": 1}]})", R"(, {"type": "box", "name": "crate", "min": [0,0,0], "max": [1,1,1]})")),
              "scene.objects[4].name: unknown key");
    // Bodies move by the simulation only; colliders stand still.
    EXPECT_EQ(error_of(scene_with(R"({"bodies": [{"object": 4}]})",
                                  R"(, {"type": "sphere", "center": [5,1,0], "radius": 1, "transform": [{"translate": [0,1,0]}]})")),
              "scene.simulation.bodies[0].object: objects[4] has a transform or keyframes: a simulated sphere moves by the "
              "simulation only (give its start as \"center\")");
    EXPECT_EQ(error_of(scene_with(R"({"bodies": [{"object": 1}]})",
                                  R"(, {"type": "plane", "normal": [1,0,0], "point": [-9,0,0], "keyframes": [{"frame": 0}, {"frame": 5, "translate": [1,0,0]}]})")),
              "scene.objects[4]: a plane with keyframes cannot be a collision plane (they stand still): list the colliders "
              "in scene.simulation.planes");
    EXPECT_EQ(error_of(scene_with(R"({"bodies": [{"object": 1}], "planes": [4]})",
                                  R"(, {"type": "plane", "normal": [1,0,0], "point": [-9,0,0], "keyframes": [{"frame": 0}, {"frame": 5, "translate": [1,0,0]}]})")),
              "scene.simulation.planes[0]: objects[4] has keyframes: a collision plane must stand still");
}

TEST(SimulationJson, StressTooMuchWorkIsALimitErrorAndDivergenceAFrameError) {
    std::string text = scene_with(R"({"bodies": [{"object": 1}], "dt": 1e-6})");
    text.replace(text.find("\"frames\": 10"), 12, "\"frames\": 100000");
    auto r = parse_scene(text, "t.json", ".");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::limit_exceeded);
    EXPECT_EQ(r.error().message.substr(0, 35), "scene.simulation: too much work: 41");

    // A stiff spring with explicit Euler at a coarse step: the amplitude grows by ~ω·dt per step
    // until the centre leaves the coordinate range; the frame says which sphere and why.
    auto d = parse_scene(scene_with(R"({"integrator": "euler", "dt": 0.01, "fps": 1, "gravity": [0,0,0], "planes": [],
        "bodies": [{"object": 1, "mass": 1e-6}], "springs": [{"a": 1, "b": [0,3,0], "k": 1e9, "rest_length": 1}]})"),
                         "t.json", ".");
    ASSERT_TRUE(d.ok()) << d.error().describe();
    EXPECT_TRUE(scene_at_frame(*d, 0).ok());
    auto diverged = scene_at_frame(*d, 9);
    ASSERT_FALSE(diverged.ok());
    EXPECT_EQ(diverged.error().message,
              "scene.objects[1]: simulated centre left [-1e12, 1e12] (the integration diverged: a smaller dt or another "
              "integrator)");
}

}  // namespace
}  // namespace imgtool::render
