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
    void clear();  // erases the line (before other output); the next step() draws it again
    void done();

private:
    std::string label_;
    std::size_t total_, count_ = 0;
    bool active_;
};

// Appends an "Examples:" block to a subcommand's help text.
void set_examples(CLI::App& sub, const std::vector<std::string>& examples);

// --shard I/N (render --frames, and the batch form below): of the items k = 0, 1, ... in their
// fixed order, shard I takes those with k % N == I, so N runs with I = 0 .. N−1 (GNU parallel, a
// Slurm job array) together do every item exactly once.
struct Shard {
    int index = 0, count = 1;
    bool selects(std::size_t k) const { return k % std::size_t(count) == std::size_t(index); }
    std::string to_string() const { return std::to_string(index) + "/" + std::to_string(count); }
};
// "I/N" in decimal digits with 0 <= I < N; anything else is invalid_argument with the message
// "--shard expects I/N with 0 <= I < N (got '...')" (a usage error for the callers).
Result<Shard> parse_shard(const std::string& text);

// The batch form of encode, convert and quantize (cli.cpp):
//     imgtool CMD [options] IN OUT                        one image, as before
//     imgtool CMD [options] IN... --out-dir DIR [--ext E] [--shard I/N]
// The inputs are taken in the order of the command line; a folder contributes its image files
// (bench/inputs.hpp: by extension, sorted by name) in its place. Output k is DIR/<stem of input
// k>.<E> (E: the command's default, or --ext); the folder is created when missing, after every
// check of the options. Two inputs with the same output name, or an output that is its input,
// are a usage error before any work (checked over all inputs, so every shard agrees).
// --shard selects the inputs k with k % N == I of that list (after expansion). Every input is
// processed even when an earlier one fails: each failure prints "imgtool: error: <file>: <what>"
// and leaves no output file (writes are atomic), and the exit status is 1 when any input failed.
// --json prints one JSON array, one object per input (a failed one: {"input", "output",
// "error"}); the text form prints the command's line per input; progress goes to stderr.
struct BatchArgs {
    std::vector<std::string> files;  // the positionals: IN OUT, or the inputs with --out-dir
    std::string out_dir, ext, shard;
};
// Adds the positional FILES and --out-dir, --ext, --shard (ext_help: what --ext chooses).
void add_batch_options(CLI::App& sub, BatchArgs& args, const std::string& files_help,
                       const std::string& ext_help);

struct BatchJob {
    std::string input, output;
};
struct BatchPlan {
    bool batch = false;          // --out-dir was given
    std::vector<BatchJob> jobs;  // IN OUT, or this shard's inputs in command-line order
    std::size_t inputs = 1;      // inputs of the batch before --shard
    Shard shard;
    std::string out_dir;         // created by run_batch (when it has jobs)
};
// Checks the positionals and batch options of `command` and fills `plan`. default_ext: the
// output extension without --ext ("" = --ext is required). Returns kExitOk, or the exit code
// after printing why (kExitUsage for a misuse, kExitFailure for a folder that cannot be read).
int plan_batch(const std::string& command, const BatchArgs& args, const std::string& default_ext,
               BatchPlan& plan);

// Runs one(job) for every job of the plan: the result is the input's JSON object, or its error.
// Single form: the error is reported (exit 1), else print_json(object) with --json or
// text(object). Batch form: as described above. Returns the exit status.
using BatchOne = std::function<Result<nlohmann::json>(const BatchJob& job)>;
int run_batch(const std::string& command, const BatchPlan& plan, bool json, const BatchOne& one,
              const std::function<void(const nlohmann::json&)>& text);

}  // namespace imgtool::cli
