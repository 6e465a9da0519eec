// Whole-process timing of commands for the benches that compare with other programs (the
// start-up bench, POV-Ray in the render bench): posix_spawn with the standard streams on
// /dev/null, wall time from spawn to exit on a monotonic clock.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

// Runs argv once; the wall time in seconds, or a negative value when the program could not be
// started or failed.
double run_once(const std::vector<std::string>& argv);
// 2 warm-ups, then max(runs, 5) timed runs (median, min, max); nullopt when the command fails.
std::optional<Measurement> time_command(const std::string& name, const std::vector<std::string>& argv, int runs);
bool program_on_path(const std::string& program);

// A scratch folder removed with its contents when it goes out of scope.
struct Scratch {
    std::filesystem::path dir;
    ~Scratch() {
        std::error_code ec;
        if (!dir.empty()) std::filesystem::remove_all(dir, ec);
    }
};

}  // namespace imgtool::bench
