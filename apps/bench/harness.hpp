// The benchmark machinery every `imgtool bench AREA` uses: warm-up runs, then the median of
// at least five timed runs of the operation alone (setup stays outside the timed function),
// measured in-process with a monotonic clock; results as a table, JSON Lines or CSV, with a
// reference library's figure and the ratio when one ran in the same process.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "color/core/error.hpp"

namespace imgtool::bench {

struct TimingOptions {
    int warmup_runs = 3;
    int runs = 5;            // at least 5 are always made
    double min_seconds = 0;  // keep running (beyond `runs`) until this much time was measured
};

struct Timing {
    double median_s = 0, min_s = 0, max_s = 0;
    int runs = 0;
};

// Times `op` (which must do the operation alone, nothing else); a `false` return aborts.
Timing time_operation(const std::function<void()>& op, const TimingOptions& options = {});

// Median of a non-empty list of seconds.
double median(std::vector<double> values);

struct Measurement {
    std::string name;   // what ran, e.g. "imgtool" or "libpng"
    std::string unit;   // of `value`, e.g. "MP/s"
    double value = 0;   // higher is better for throughputs
    Timing timing;
};

// One result: a case (input), an operation and variant, the project's figure and optionally a
// reference library's figure with ratio = ours / reference.
struct Record {
    std::string area;       // "io", "codec", ...
    std::string input;      // file or case name
    std::string operation;  // "read", "write", ...
    std::string variant;    // format, codec, method ...
    Measurement measured;
    std::optional<Measurement> reference;
    nlohmann::json extra = nlohmann::json::object();  // area-specific figures (bytes, PSNR, ...)

    std::optional<double> ratio() const;
    nlohmann::json to_json() const;
};

class Report {
public:
    void add(Record record) { records_.push_back(std::move(record)); }
    const std::vector<Record>& records() const { return records_; }

    // Aligned table on stdout.
    void print_table() const;
    // One JSON object per line on stdout.
    void print_json_lines() const;
    // CSV with a header row, written atomically.
    Status write_csv(const std::string& path) const;

private:
    std::vector<Record> records_;
};

}  // namespace imgtool::bench
