// The simulation bench: one record per integrator and step dt, the errors against closed-form
// solutions as extras (problems as data, one measuring function for all).
#include "apps/bench/bench_sim.hpp"

#include <cmath>
#include <functional>
#include <sstream>

#include "apps/cli.hpp"
#include "render/scene/simulation.hpp"

namespace imgtool::bench {

namespace {

using render::Vec3;
namespace sim = render::sim;

// A problem with a known solution x(t) of its one body.
struct Problem {
    sim::Params params;  // everything but the integrator and dt
    double duration_s;
    std::function<Vec3(double)> exact;
};

// (a) A projectile from the origin at v0 = (3, 10, 0) m/s under g = (0, −9.81, 0) for 2 s:
// x(t) = v0·t + ½·g·t², no drag, no contacts. Both Euler variants are off by ½·g·t·dt
// (opposite signs); RK4 is exact for a quadratic in t, so its error is rounding only.
Problem projectile() {
    Problem p;
    p.params.gravity = {0, -9.81, 0};
    p.params.bodies.push_back({Vec3(0), Vec3(3, 10, 0), 1, 0.1, 1});
    p.duration_s = 2;
    p.exact = [g = p.params.gravity](double t) { return Vec3(3, 10, 0) * t + g * (0.5 * t * t); };
    return p;
}

// (b) A mass m = 1 kg on a spring k = 1 N/m of rest length 0 from a fixed point at the origin,
// released at A = 1 m with no gravity: x(t) = A·cos(ωt), ω = √(k/m) = 1 rad/s, for 10 s
// (1.6 periods). Energy ½·k·A² = 0.5 J.
Problem spring() {
    Problem p;
    p.params.gravity = Vec3(0);
    p.params.bodies.push_back({Vec3(1, 0, 0), Vec3(0), 1, 0.1, 1});
    sim::Spring s;
    s.a.body = 0;
    s.b.anchor = Vec3(0);
    s.stiffness = 1;
    s.rest_length = 0;
    p.params.springs.push_back(s);
    p.duration_s = 10;
    p.exact = [](double t) { return Vec3(std::cos(t), 0, 0); };
    return p;
}

sim::Params with(sim::Params p, sim::Integrator integrator, double dt) {
    p.integrator = integrator;
    p.dt = dt;
    return p;
}

// max over the steps k·dt ≤ duration of |x_k − x(k·dt)|.
double max_position_error(const Problem& problem, sim::Integrator integrator, double dt) {
    const sim::Params p = with(problem.params, integrator, dt);
    sim::State s = sim::initial_state(p);
    sim::Stepper stepper(p);
    const auto n = std::int64_t(std::llround(problem.duration_s / dt));
    double worst = 0;
    for (std::int64_t k = 1; k <= n; ++k) {
        stepper.step(s);
        worst = std::max(worst, length(s.x[0] - problem.exact(double(k) * dt)));
    }
    return worst;
}

struct EnergyDrift {
    double end = 0, max = 0;  // |E − E0| / E0 at the last step, and the largest on the way
};
EnergyDrift energy_drift(const sim::Params& p, int steps) {
    sim::State s = sim::initial_state(p);
    sim::Stepper stepper(p);
    const double e0 = sim::energy(p, s);
    EnergyDrift d;
    for (int k = 0; k < steps; ++k) {
        stepper.step(s);
        const double rel = std::abs(sim::energy(p, s) - e0) / e0;
        d.max = std::max(d.max, rel);
        d.end = rel;
    }
    return d;
}

// The error's order between two steps: log(e1/e2) / log(dt1/dt2); null where an error is
// rounding (RK4 on the projectile) or the integration blew up.
nlohmann::json order(double e1, double dt1, double e2, double dt2) {
    if (!(e1 > 1e-12 && e2 > 1e-12 && std::isfinite(e1) && std::isfinite(e2))) return nullptr;
    return std::log(e1 / e2) / std::log(dt1 / dt2);
}

}  // namespace

Result<Report> run_sim_bench(const SimBenchOptions& options) {
    std::vector<sim::Integrator> integrators;
    for (const std::string& name : options.integrators) {
        bool found = false;
        for (sim::Integrator i : {sim::Integrator::euler, sim::Integrator::symplectic, sim::Integrator::rk4})
            if (name == sim::to_string(i)) {
                integrators.push_back(i);
                found = true;
            }
        if (!found) return make_error(ErrorKind::invalid_argument, "bench sim: unknown integrator \"" + name + "\"");
    }
    for (double dt : options.steps)
        if (!(dt > 0 && dt <= 1)) return make_error(ErrorKind::invalid_argument, "bench sim: steps must be in (0, 1]");
    if (options.energy_steps < 1) return make_error(ErrorKind::invalid_argument, "bench sim: --energy-steps must be >= 1");

    const Problem ballistic = projectile(), oscillator = spring();
    Report report;
    cli::Progress progress("bench sim", integrators.size());
    for (sim::Integrator integrator : integrators) {
        progress.step(std::string(sim::to_string(integrator)));
        double previous_error = 0, previous_dt = 0;
        for (double dt : options.steps) {
            const double projectile_error = max_position_error(ballistic, integrator, dt);
            const double spring_error = max_position_error(oscillator, integrator, dt);
            const sim::Params p = with(oscillator.params, integrator, dt);
            const EnergyDrift drift = energy_drift(p, options.energy_steps);
            // Run time: the spring's 10⁴ steps (forces, the integrator's stages, contacts).
            volatile double sink = 0;
            const Timing t = time_operation(
                [&] {
                    sim::State s = sim::initial_state(p);
                    sim::Stepper stepper(p);
                    for (int k = 0; k < options.energy_steps; ++k) stepper.step(s);
                    sink = s.x[0].x;
                },
                options.timing);
            (void)sink;
            Record r;
            r.area = "sim";
            std::ostringstream input;
            input << "dt " << dt;
            r.input = input.str();
            r.operation = "step";
            r.variant = std::string(sim::to_string(integrator));
            r.measured = {"imgtool", "ns", t.median_s * 1e9 / options.energy_steps, t};
            r.extra = {{"dt", dt},
                       {"projectile_err_m", projectile_error},
                       {"spring_err_m", spring_error},
                       {"spring_order", previous_dt > 0 ? order(previous_error, previous_dt, spring_error, dt)
                                                        : nlohmann::json(nullptr)},
                       {"energy_steps", options.energy_steps},
                       {"energy_drift", drift.end},
                       {"max_energy_drift", drift.max}};
            report.add(std::move(r));
            previous_error = spring_error;
            previous_dt = dt;
        }
    }
    return report;
}

}  // namespace imgtool::bench
