// The imgtool command line: a table of subcommands, each in its own file, plus the shared
// pieces every subcommand uses (error reporting, exit codes, JSON, progress on stderr).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "color/core/error.hpp"

namespace imgtool::cli {

// Exit codes of every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // bad input or failed operation
inline constexpr int kExitUsage = 2;    // usage error (unknown option, missing argument)

// A subcommand: setup() adds its options to `sub` and returns the function that runs it.
struct Subcommand {
    const char* name;
    const char* summary;
    std::function<std::function<int()>(CLI::App& sub)> setup;
};

// One entry per file cmd_*.cpp.
Subcommand info_command();
Subcommand convert_command();
Subcommand compare_command();
Subcommand encode_command();
Subcommand decode_command();
Subcommand seq_command();
Subcommand quantize_command();
Subcommand bench_command();  // in the module imgtool_bench.so (see main.cpp)
Subcommand demo_command();
Subcommand color_command();
Subcommand gamut_command();
Subcommand render_command();

// The bench module's entry point: `extern "C" BenchModuleEntry imgtool_bench_command_v1`,
// returning bench_command.
using BenchModuleEntry = Subcommand (*(*)())();
inline constexpr const char* kBenchModuleSymbol = "imgtool_bench_command_v1";
inline constexpr const char* kBenchSummary =
    "Benchmarks: run time (median of >= 5 runs) against a reference library";

// Prints "imgtool: error: <path>: <message>" on stderr; returns kExitFailure.
int report(const Error& error);
// Prints "imgtool: warning: ..." on stderr.
void warn(const std::string& message);

// JSON for an Error: {"kind", "message", "path", "offset"}.
nlohmann::json to_json(const Error& error);
// Prints a JSON value to stdout, indented, followed by a newline.
void print_json(const nlohmann::json& value);

// Progress on stderr, only when stderr is a terminal: "label  i/n  item".
class Progress {
public:
    Progress(std::string label, std::size_t total);
    ~Progress();
    void step(const std::string& item);
    void done();

private:
    std::string label_;
    std::size_t total_, count_ = 0;
    bool active_;
};

// Appends an "Examples:" block to a subcommand's help text.
void set_examples(CLI::App& sub, const std::vector<std::string>& examples);

}  // namespace imgtool::cli
