// `imgtool bench sim`: the three integrators of the scene simulation (render/scene/simulation.hpp)
// at a range of steps dt, on problems with closed-form solutions: run time per step, the
// position error of (a) a projectile, x(t) = x0 + v0·t + ½·g·t² (no contacts), and (b) a mass on
// a spring, x(t) = A·cos(ωt), the observed order of the spring's error between neighbouring
// steps, and the relative energy drift |E(T) − E(0)| / E(0) of the spring over 10⁴ steps — which
// integrator is stable, and how accurate, at which step.
#pragma once

#include <string>
#include <vector>

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

struct SimBenchOptions {
    std::vector<std::string> integrators = {"euler", "symplectic", "rk4"};
    std::vector<double> steps = {0.1, 0.03, 0.01, 0.003, 0.001};  // dt, s
    int energy_steps = 10000;
    TimingOptions timing;
};

Result<Report> run_sim_bench(const SimBenchOptions& options);

}  // namespace imgtool::bench
