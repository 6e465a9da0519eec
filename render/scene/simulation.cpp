// The equations of motion of the scene's simulated spheres and their three integrators (the
// course's "Differentialgleichungen", course-notes-de.txt line 29; the notes name the topic only,
// the schemes are the standard ones, e.g. Hairer, Lubich, Wanner, "Geometric Numerical
// Integration", ch. I.1), and the contact resolution after each step.
#include "render/scene/simulation.hpp"

#include <algorithm>
#include <cmath>

namespace imgtool::render::sim {

std::string_view to_string(Integrator integrator) {
    switch (integrator) {
        case Integrator::euler: return "euler";
        case Integrator::symplectic: return "symplectic";
        case Integrator::rk4: return "rk4";
    }
    return "?";
}

State initial_state(const Params& p) {
    State s;
    for (const Body& b : p.bodies) {
        s.x.push_back(b.position);
        s.v.push_back(b.velocity);
    }
    return s;
}

namespace {

Vec3 end_position(const SpringEnd& e, const std::vector<Vec3>& x) {
    return e.body >= 0 ? x[std::size_t(e.body)] : e.anchor;
}
Vec3 end_velocity(const SpringEnd& e, const std::vector<Vec3>& v) {
    return e.body >= 0 ? v[std::size_t(e.body)] : Vec3(0);
}

// The force on end a of spring s (end b gets its negative).
Vec3 spring_force(const Spring& s, const std::vector<Vec3>& x, const std::vector<Vec3>& v) {
    const Vec3 d = end_position(s.a, x) - end_position(s.b, x);
    const double len = length(d);
    if (!(len > 0)) return Vec3(0);  // coincident ends: no direction to pull along
    const Vec3 u = d / len;
    const double stretch = len - s.rest_length;
    const double rate = dot(end_velocity(s.a, v) - end_velocity(s.b, v), u);
    return u * -(s.stiffness * stretch + s.damping * rate);
}

}  // namespace

void accelerations(const Params& p, const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                   std::vector<Vec3>& a) {
    const std::size_t n = p.bodies.size();
    a.assign(n, Vec3(0));  // forces first, divided by the masses below
    for (std::size_t i = 0; i < n; ++i) a[i] = v[i] * -p.drag;
    for (const Spring& s : p.springs) {
        const Vec3 f = spring_force(s, x, v);
        if (s.a.body >= 0) a[std::size_t(s.a.body)] += f;
        if (s.b.body >= 0) a[std::size_t(s.b.body)] -= f;
    }
    for (std::size_t i = 0; i < n; ++i) a[i] = p.gravity + a[i] / p.bodies[i].mass;
}

double energy(const Params& p, const State& s) {
    double e = 0;
    for (std::size_t i = 0; i < p.bodies.size(); ++i) {
        const double m = p.bodies[i].mass;
        e += 0.5 * m * dot(s.v[i], s.v[i]) - m * dot(p.gravity, s.x[i]);
    }
    for (const Spring& sp : p.springs) {
        const double stretch = length(end_position(sp.a, s.x) - end_position(sp.b, s.x)) - sp.rest_length;
        e += 0.5 * sp.stiffness * stretch * stretch;
    }
    return e;
}

Vec3 momentum(const Params& p, const State& s) {
    Vec3 m(0);
    for (std::size_t i = 0; i < p.bodies.size(); ++i) m += s.v[i] * p.bodies[i].mass;
    return m;
}

void Stepper::step(State& s) {
    integrate(s);
    resolve_contacts(s);
}

void Stepper::integrate(State& s) {
    const double dt = p_.dt;
    const std::size_t n = s.x.size();
    switch (p_.integrator) {
        case Integrator::euler:
            // Explicit (forward) Euler, first order: both from the state at t,
            //   x(t + dt) = x + v·dt,   v(t + dt) = v + a(x, v)·dt.
            // Not stable for oscillators: on a spring the energy grows by (1 + ω²dt²) per step.
            accelerations(p_, s.x, s.v, a_);
            for (std::size_t i = 0; i < n; ++i) {
                s.x[i] += s.v[i] * dt;
                s.v[i] += a_[i] * dt;
            }
            break;
        case Integrator::symplectic:
            // Semi-implicit (symplectic) Euler, first order: the velocity first, then the
            // position with the new velocity,
            //   v(t + dt) = v + a(x, v)·dt,   x(t + dt) = x + v(t + dt)·dt.
            // Symplectic for forces that depend on x only: the energy of an oscillator stays
            // within a band of relative width ~ω·dt for all time instead of drifting.
            accelerations(p_, s.x, s.v, a_);
            for (std::size_t i = 0; i < n; ++i) {
                s.v[i] += a_[i] * dt;
                s.x[i] += s.v[i] * dt;
            }
            break;
        case Integrator::rk4: {
            // Classical Runge–Kutta, fourth order, on y = (x, v), y' = f(y) = (v, a(x, v)):
            //   k1 = f(y),  k2 = f(y + dt/2·k1),  k3 = f(y + dt/2·k2),  k4 = f(y + dt·k3),
            //   y(t + dt) = y + dt/6·(k1 + 2·k2 + 2·k3 + k4).
            // Accurate (error ~dt⁴) but not symplectic: an oscillator slowly loses energy.
            // kx_, kv_ accumulate k1 + 2·k2 + 2·k3 + k4 of the x and v parts; x1_, v1_ hold the
            // stage's argument y + c·dt·k.
            kx_.assign(n, Vec3(0));
            kv_.assign(n, Vec3(0));
            x1_ = s.x;
            v1_ = s.v;
            static constexpr double kStage[4] = {0.5, 0.5, 1.0, 0.0};  // c of the next stage
            static constexpr double kWeight[4] = {1, 2, 2, 1};
            for (int stage = 0; stage < 4; ++stage) {
                accelerations(p_, x1_, v1_, a_);  // k_stage = (v1_, a_)
                for (std::size_t i = 0; i < n; ++i) {
                    const Vec3 kx = v1_[i], kv = a_[i];
                    kx_[i] += kx * kWeight[stage];
                    kv_[i] += kv * kWeight[stage];
                    x1_[i] = s.x[i] + kx * (kStage[stage] * dt);
                    v1_[i] = s.v[i] + kv * (kStage[stage] * dt);
                }
            }
            for (std::size_t i = 0; i < n; ++i) {
                s.x[i] += kx_[i] * (dt / 6);
                s.v[i] += kv_[i] * (dt / 6);
            }
            break;
        }
    }
}

void Stepper::resolve_contacts(State& s) const {
    const std::size_t n = s.x.size();
    if (p_.sphere_collisions) {
        // Sphere–sphere: where |x_j − x_i| < r_i + r_j, with contact normal n̂ = (x_j − x_i)/|…|,
        // (1) push the two apart along n̂ by the penetration depth, shared in proportion to the
        //     inverse masses (the centre of mass stays where it is), so they do not sink into
        //     each other;
        // (2) if they approach (v_rel = <v_j − v_i, n̂> < 0), the impulse
        //     J = −(1 + e)·v_rel / (1/m_i + 1/m_j), e = min(e_i, e_j), changes v_i by −J/m_i·n̂
        //     and v_j by +J/m_j·n̂: momentum is conserved, the normal relative speed becomes
        //     −e·v_rel (e = 1 elastic, e = 0 they stay together).
        for (std::size_t i = 0; i < n; ++i) {
            const Body& bi = p_.bodies[i];
            for (std::size_t j = i + 1; j < n; ++j) {
                const Body& bj = p_.bodies[j];
                const Vec3 d = s.x[j] - s.x[i];
                const double r = bi.radius + bj.radius;
                const double dist2 = dot(d, d);
                if (!(dist2 < r * r)) continue;
                const double dist = std::sqrt(dist2);
                const Vec3 nrm = dist > 0 ? d / dist : Vec3(0, 1, 0);
                const double wi = 1 / bi.mass, wj = 1 / bj.mass, w = wi + wj;
                const double depth = r - dist;
                s.x[i] -= nrm * (depth * wi / w);
                s.x[j] += nrm * (depth * wj / w);
                const double vrel = dot(s.v[j] - s.v[i], nrm);
                if (vrel < 0) {
                    const double e = std::min(bi.restitution, bj.restitution);
                    const double impulse = -(1 + e) * vrel / w;
                    s.v[i] -= nrm * (impulse * wi);
                    s.v[j] += nrm * (impulse * wj);
                }
            }
        }
    }
    // Sphere–plane: where the signed distance of the sphere's surface to the plane
    // <x − P, n̂> − r is negative, move the centre out along n̂ by that much (no sinking) and,
    // if the sphere moves into the plane (<v, n̂> < 0), reflect the normal velocity with the
    // body's restitution: v −= (1 + e)·<v, n̂>·n̂. A ball dropped from height h then rises to
    // e²·h (its speed √(2gh) becomes e·√(2gh)).
    for (const CollisionPlane& pl : p_.planes) {
        for (std::size_t i = 0; i < n; ++i) {
            const Body& b = p_.bodies[i];
            const double gap = dot(s.x[i] - pl.point, pl.normal) - b.radius;
            if (!(gap < 0)) continue;
            s.x[i] -= pl.normal * gap;
            const double vn = dot(s.v[i], pl.normal);
            if (vn < 0) s.v[i] -= pl.normal * ((1 + b.restitution) * vn);
        }
    }
}

double work_per_step(const Params& p) {
    const double n = double(p.bodies.size());
    const double forces = n + double(p.springs.size());
    const double stages = p.integrator == Integrator::rk4 ? 4 : 1;
    const double pairs = p.sphere_collisions ? n * (n - 1) / 2 : 0;
    return stages * forces + pairs + n * double(p.planes.size());
}

Simulation::Simulation(Params p, double fps, double end_time)
    : p_(std::move(p)), fps_(fps), end_time_(std::max(0.0, end_time)) {
    checkpoints_.emplace(0, initial_state(p_));
}

std::int64_t Simulation::total_steps() const {
    return std::int64_t(std::ceil(end_time_ / p_.dt - 1e-9));
}

State Simulation::advance_to(std::int64_t n) const {
    n = std::max<std::int64_t>(n, 0);
    auto it = std::prev(checkpoints_.upper_bound(n));  // step 0 is always there
    State s = it->second;
    Stepper stepper(p_);
    for (std::int64_t k = it->first; k < n; ++k) stepper.step(s);
    steps_integrated_ += n - it->first;
    if (it->first != n) {
        if (checkpoints_.size() >= kMaxCheckpoints) {
            // Thin out every second checkpoint after step 0 (kept: 0 and the latest), so that
            // random access stays within a bounded distance of one. Which checkpoints exist
            // changes the cost only: a step is a pure function of the state.
            bool drop = false;
            for (auto c = std::next(checkpoints_.begin()); c != checkpoints_.end() && std::next(c) != checkpoints_.end();) {
                c = drop ? checkpoints_.erase(c) : std::next(c);
                drop = !drop;
            }
        }
        checkpoints_.emplace(n, s);
    }
    return s;
}

State Simulation::state_at_step(std::int64_t n) const {
    std::lock_guard lock(mutex_);
    return advance_to(n);
}

std::vector<Vec3> Simulation::positions_at_frame(double frame) const {
    const double t = std::clamp(frame / fps_, 0.0, end_time_);
    // Snap times within 1e-9 steps of a step to it: frame/fps/dt is rarely exact in binary
    // (1.25 / 0.005 = 249.99999999999997) and should not cost an interpolation.
    const double steps = t / p_.dt;
    double whole = std::floor(steps);
    double frac = steps - whole;
    if (frac > 1 - 1e-9) {
        whole += 1;
        frac = 0;
    } else if (frac < 1e-9) {
        frac = 0;
    }
    std::lock_guard lock(mutex_);
    const State a = advance_to(std::int64_t(whole));
    if (frac == 0) return a.x;
    const State b = advance_to(std::int64_t(whole) + 1);
    std::vector<Vec3> x(a.x.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = lerp(a.x[i], b.x[i], frac);
    return x;
}

std::int64_t Simulation::steps_integrated() const {
    std::lock_guard lock(mutex_);
    return steps_integrated_;
}

}  // namespace imgtool::render::sim
