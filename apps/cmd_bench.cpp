// imgtool bench AREA ...: run-time benchmarks, one sub-subcommand per area, built from the area
// table (apps/bench/bench_commands.hpp: io, codec, seq, render, raster, sim, color, quantize,
// startup), all printing through the shared harness (table, --json lines, --csv file); and
// `bench all` (apps/bench/bench_all.hpp), every area in one run with a summary and plots.
#include <malloc.h>

#include <memory>

#include "apps/bench/bench_all.hpp"
#include "apps/bench/bench_commands.hpp"
#include "apps/cli.hpp"

namespace imgtool::cli {

namespace {

// The options every area has.
struct OutputArgs {
    bool json = false;
    std::string csv;
    int runs = 5;
};

void add_output_options(CLI::App& sub, OutputArgs& out) {
    sub.add_flag("--json", out.json, "Print one JSON object per result (JSON Lines)");
    sub.add_option("--csv", out.csv, "Also write the results as CSV to this file");
    sub.add_option("--runs", out.runs, "Timed runs per measurement (median reported; min 5)")
        ->check(CLI::Range(5, 1000))
        ->capture_default_str();
}

// Steady allocation behaviour for timing: glibc adapts its mmap and trim thresholds while a
// program runs, so the same operation could page-fault its buffers in one case and not in the
// next (measured: a 2x swing of decode MP/s). Large fixed thresholds keep freed memory in the
// heap for every case alike.
void steady_malloc() {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

int emit(const bench::Report& report, const OutputArgs& out) {
    if (out.json) {
        report.print_json_lines();
    } else {
        report.print_table();
    }
    if (!out.csv.empty()) {
        if (auto st = report.write_csv(out.csv); !st) return cli::report(st.error());
    }
    return kExitOk;
}

}  // namespace

Subcommand bench_command() {
    return {"bench", kBenchSummary, [](CLI::App& sub) -> std::function<int()> {
                sub.require_subcommand(1);
                std::vector<std::pair<CLI::App*, std::function<int()>>> runners;
                for (const bench::AreaCommand& area : bench::area_commands()) {
                    CLI::App* a = sub.add_subcommand(area.name, area.summary);
                    auto out = std::make_shared<OutputArgs>();
                    out->runs = area.default_runs;
                    auto run = area.setup(*a);
                    add_output_options(*a, *out);
                    set_examples(*a, area.examples);
                    runners.emplace_back(a, [run, out] {
                        auto report = run(out->runs);
                        if (!report) return cli::report(report.error());
                        return emit(*report, *out);
                    });
                }
                CLI::App* all = sub.add_subcommand(
                    "all", "Every area on the shipped data: AREA.csv, summary.md (ours, the reference, the "
                           "ratio per capability) and SVG plots in one folder; --quick in a few minutes");
                runners.emplace_back(all, bench::setup_all_command(*all));
                set_examples(sub, {"imgtool bench io data/images --json",
                                   "imgtool bench codec --lossless data/images",
                                   "imgtool bench codec --lossy data/images",
                                   "imgtool bench seq data/sequence", "imgtool bench color data/images",
                                   "imgtool bench quantize data/images", "imgtool bench render",
                                   "imgtool bench raster", "imgtool bench sim", "imgtool bench startup",
                                   "imgtool bench all --quick"});
                return [runners] {
                    steady_malloc();
                    for (const auto& [app, run] : runners)
                        if (app->parsed()) return run();
                    return kExitUsage;
                };
            }};
}

}  // namespace imgtool::cli

// The module's entry point (apps/main.cpp loads it for `imgtool bench`).
extern "C" __attribute__((visibility("default"))) imgtool::cli::Subcommand (*imgtool_bench_command_v1())() {
    return &imgtool::cli::bench_command;
}
