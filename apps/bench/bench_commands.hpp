// The table of `imgtool bench AREA` subcommands (apps/cmd_bench.cpp builds the CLI from it, as
// apps/main.cpp builds the top-level subcommands from its table): per area the name, the summary
// --help prints, the examples, the default of --runs, and setup(), which adds the area's own
// options to its CLI::App and returns the function that runs the area with the parsed values.
// The output options (--json, --csv, --runs) are the same for every area and added by cmd_bench.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

struct AreaCommand {
    const char* name;
    const char* summary;
    std::vector<std::string> examples;
    int default_runs = 5;
    // Adds the options; the returned function runs the area with `runs` timed runs.
    std::function<std::function<Result<Report>(int runs)>(CLI::App& sub)> setup;
};

// Every area, in the order `imgtool bench --help` lists them (`all` is added by cmd_bench).
std::vector<AreaCommand> area_commands();

}  // namespace imgtool::bench
