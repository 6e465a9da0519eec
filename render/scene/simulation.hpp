// Animation by simulation (the course's "Bewegungsparameter", "Animation/Simulation" and
// "Differentialgleichungen", course-notes-de.txt lines 22, 24, 29): rigid spheres as point masses
// under gravity, linear drag and springs, the equations of motion x' = v, v' = a(x, v)
// integrated with a fixed step by explicit Euler, semi-implicit (symplectic) Euler or classical
// Runge–Kutta 4; after every step sphere–plane and sphere–sphere contacts are resolved by impulses
// with restitution and a positional correction. The scene's "simulation" block
// (render/scene/SCENE.md, "Simulation") is parsed into Params by simulation_json.cpp; frame f of
// the scene shows the state at t = f / fps (render/scene/hierarchy.cpp).
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string_view>
#include <vector>

#include "render/scene/vec.hpp"

namespace imgtool::render::sim {

enum class Integrator { euler, symplectic, rk4 };
// "euler", "symplectic", "rk4" (the scene's names).
std::string_view to_string(Integrator integrator);

// A simulated sphere: its state at t = 0 and its constants.
struct Body {
    Vec3 position, velocity;  // centre (world space, m) and velocity (m/s) at t = 0
    double mass = 1;          // kg, > 0
    double radius = 1;        // m, the sphere's radius (collision shape)
    double restitution = 0.8; // e in [0, 1]: normal speed after a contact = e · before
};
// One end of a spring: a body, or (body < 0) a fixed point in world space.
struct SpringEnd {
    int body = -1;
    Vec3 anchor;
};
// Hooke's spring with a dashpot along its axis: F_a = −[k·(|d| − L) + c·<v_a − v_b, d̂>]·d̂,
// d = x_a − x_b, F_b = −F_a; potential ½·k·(|d| − L)².
struct Spring {
    SpringEnd a, b;
    double stiffness = 0;    // k, N/m
    double rest_length = 0;  // L, m
    double damping = 0;      // c, N·s/m
};
// A collision plane: the half-space behind `normal` (unit) is solid.
struct CollisionPlane {
    Vec3 point, normal;
};

struct Params {
    Integrator integrator = Integrator::symplectic;
    double dt = 0.005;             // s, the fixed step
    Vec3 gravity{0, -9.81, 0};     // m/s²
    double drag = 0;               // linear air resistance: F = −drag·v (N·s/m)
    bool sphere_collisions = true; // contacts between bodies
    std::vector<Body> bodies;
    std::vector<Spring> springs;
    std::vector<CollisionPlane> planes;
};

// Positions and velocities of all bodies at one instant.
struct State {
    std::vector<Vec3> x, v;
};

State initial_state(const Params& p);
// a_i = g + (F_springs,i − drag·v_i) / m_i for every body, into `a` (resized).
void accelerations(const Params& p, const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                   std::vector<Vec3>& a);
// Mechanical energy Σ ½m|v|² − Σ m<g, x> + Σ_springs ½k(|d| − L)² (J); drag, dampers and
// inelastic contacts dissipate it, the integrators' errors change it.
double energy(const Params& p, const State& s);
// Σ m·v (kg·m/s).
Vec3 momentum(const Params& p, const State& s);

// Advances a State by the fixed step dt. One Stepper per thread (it owns scratch buffers).
class Stepper {
public:
    explicit Stepper(const Params& p) : p_(p) {}
    // One step: integrate(), then resolve_contacts().
    void step(State& s);
    // The integrator alone (no contacts): x(t + dt), v(t + dt) from x(t), v(t).
    void integrate(State& s);
    // Contacts after a step: every overlapping pair of bodies, then every body against every
    // plane (planes last, so that no sphere is left inside a plane by a pair's correction).
    void resolve_contacts(State& s) const;

private:
    const Params& p_;
    std::vector<Vec3> a_, x1_, v1_, kx_, kv_;
};

// Work of one step in pair and force terms (the parser's limit on a scene's total work).
double work_per_step(const Params& p);

// A scene's simulation: the state after n steps, and the positions at a frame's time, from
// t = 0 with the fixed step. States are cached at checkpoints (the steps asked for, at most
// kMaxCheckpoints of them), and a request integrates on from the nearest checkpoint at or before
// it, so rendering the frames in order costs the total number of steps once, and frames in any
// order give the same positions (a step is a pure function of the state). Thread-safe.
class Simulation {
public:
    static constexpr std::size_t kMaxCheckpoints = 64;

    // `end_time`: the time of the scene's last frame; later times are clamped to it.
    Simulation(Params p, double fps, double end_time);

    const Params& params() const { return p_; }
    double fps() const { return fps_; }
    double end_time() const { return end_time_; }
    // Steps from t = 0 to the scene's last frame.
    std::int64_t total_steps() const;

    State state_at_step(std::int64_t n) const;
    // Body centres at t = clamp(frame, 0, end)/fps: the state after n = ⌊t/dt⌋ steps, linearly
    // interpolated towards step n + 1 by t/dt − n (the fraction only for times between steps,
    // e.g. motion-blur shutter samples).
    std::vector<Vec3> positions_at_frame(double frame) const;
    // Steps integrated by this object since it was made (tests: rendering in order is O(steps)).
    std::int64_t steps_integrated() const;

private:
    // Under the lock: the state after n steps, integrated on from the nearest checkpoint.
    State advance_to(std::int64_t n) const;

    Params p_;
    double fps_, end_time_;
    mutable std::mutex mutex_;
    mutable std::map<std::int64_t, State> checkpoints_;
    mutable std::int64_t steps_integrated_ = 0;
};

}  // namespace imgtool::render::sim
