// The summary of `imgtool bench all`: one row per capability (what a user would ask: "JPEG
// encode q75 4:2:0", "PNG read", "k-means 256 colours", "RK4 at dt=0.01"), derived from the
// areas' records by one rule per area (bench_summary.cpp). A row's figures are medians over the
// records of the capability (the inputs: images, or the shard's images):
//   ours       median of the records' measured values, in their unit
//   reference  the reference library the records name and the median of its values
//   ratio      ours / reference of those two medians: > 1 is better for throughputs (MP/s,
//              Mrays/s, Mtri/s) and PSNR, < 1 is better for times (ms, ns)
//   figures    the area's figures of merit beside the speed (bits per pixel, PSNR, RMSE,
//              error against a closed form ...), medians as well
// Then the Markdown file with the machine (cores, CPU model), date, mode and run times.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

// What one area of `bench all` gave.
struct AreaResult {
    std::string name;              // "io", "codec-lossless", ...
    std::optional<Report> report;  // set when it ran
    std::optional<Error> error;    // set when it failed
    std::string note;              // why it was skipped, or what it ran without
    double seconds = 0;            // wall time
};

struct SummaryRow {
    std::string area, capability;
    Measurement ours;                      // value = the median; timing of the first record
    std::optional<Measurement> reference;  // likewise
    std::optional<double> ratio;           // ours.value / reference->value
    std::vector<std::pair<std::string, double>> figures;  // label, median
    int records = 0;                       // how many records the medians are over
    nlohmann::json to_json() const;
};

std::vector<SummaryRow> summarize(const std::vector<AreaResult>& areas);

struct MachineInfo {
    unsigned cores = 0;     // std::thread::hardware_concurrency
    std::string cpu;        // "model name" of /proc/cpuinfo ("unknown" without it)
    std::string date;       // local time, ISO 8601
};
MachineInfo machine_info();

struct SummaryContext {
    MachineInfo machine;
    bool quick = false;
    std::string shard;      // "I/N", or empty
    double total_seconds = 0;
};

// The Markdown table alone (also printed to stdout).
std::string summary_table_markdown(const std::vector<SummaryRow>& rows);
// The whole summary.md: title, run line, table, the areas' times, notes and errors.
std::string summary_markdown(const std::vector<SummaryRow>& rows, const std::vector<AreaResult>& areas,
                             const SummaryContext& context);

// A number with about three significant digits ("1234", "123", "12.3", "1.23", "0.0123";
// "1.20e-13", "1.64e+43" below 0.001 and from 10^6).
std::string format_figure(double value);

}  // namespace imgtool::bench
