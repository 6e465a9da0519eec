// Benchmark timing (warm-up + median of ≥ 5 runs) and result output.
#include "apps/bench/harness.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "color/core/file_io.hpp"

namespace imgtool::bench {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Timing time_operation(const std::function<void()>& op, const TimingOptions& options) {
    using clock = std::chrono::steady_clock;
    for (int i = 0; i < options.warmup_runs; ++i) op();
    std::vector<double> seconds;
    double total = 0;
    const int runs = std::max(5, options.runs);
    while (int(seconds.size()) < runs || total < options.min_seconds) {
        auto t0 = clock::now();
        op();
        double s = std::chrono::duration<double>(clock::now() - t0).count();
        seconds.push_back(s);
        total += s;
        if (seconds.size() >= 1000) break;
    }
    Timing t;
    t.runs = int(seconds.size());
    t.median_s = median(seconds);
    t.min_s = *std::min_element(seconds.begin(), seconds.end());
    t.max_s = *std::max_element(seconds.begin(), seconds.end());
    return t;
}

std::optional<double> Record::ratio() const {
    if (!reference || reference->value == 0) return std::nullopt;
    return measured.value / reference->value;
}

namespace {
nlohmann::json measurement_json(const Measurement& m) {
    return {{"name", m.name},
            {"value", m.value},
            {"unit", m.unit},
            {"median_s", m.timing.median_s},
            {"min_s", m.timing.min_s},
            {"max_s", m.timing.max_s},
            {"runs", m.timing.runs}};
}

std::string fixed(double v, int digits) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}
}  // namespace

nlohmann::json Record::to_json() const {
    nlohmann::json j{{"area", area},
                     {"input", input},
                     {"operation", operation},
                     {"variant", variant},
                     {"measured", measurement_json(measured)}};
    if (reference) {
        j["reference"] = measurement_json(*reference);
        if (auto r = ratio()) j["ratio"] = *r;
    }
    for (auto& [k, v] : extra.items()) j[k] = v;
    return j;
}

void Report::print_table() const {
    std::cout << std::left << std::setw(18) << "input" << std::setw(8) << "op" << std::setw(10)
              << "variant" << std::right << std::setw(12) << "imgtool" << std::setw(10)
              << "median" << std::setw(12) << "reference" << std::setw(8) << "ratio"
              << "  extra\n";
    for (const Record& r : records_) {
        std::string input = r.input;
        if (auto slash = input.find_last_of('/'); slash != std::string::npos)
            input = input.substr(slash + 1);
        std::cout << std::left << std::setw(18) << input.substr(0, 17) << std::setw(8)
                  << r.operation << std::setw(10) << r.variant << std::right << std::setw(12)
                  << (fixed(r.measured.value, 1) + " " + r.measured.unit).substr(0, 12)
                  << std::setw(10) << (fixed(r.measured.timing.median_s * 1e3, 2) + "ms");
        if (r.reference) {
            std::cout << std::setw(12)
                      << (fixed(r.reference->value, 1) + " " + r.reference->unit).substr(0, 12)
                      << std::setw(8) << fixed(r.ratio().value_or(0), 2);
        } else {
            std::cout << std::setw(12) << "-" << std::setw(8) << "-";
        }
        std::cout << " ";
        for (auto& [k, v] : r.extra.items()) {
            std::cout << " " << k << "=";
            if (v.is_string()) {
                std::cout << v.get<std::string>();
            } else if (v.is_number_float()) {
                std::cout << std::setprecision(4) << v.get<double>() << std::setprecision(6);
            } else {
                std::cout << v.dump();
            }
        }
        std::cout << "\n";
    }
}

void Report::print_json_lines() const {
    for (const Record& r : records_) std::cout << r.to_json().dump() << "\n";
}

Status Report::write_csv(const std::string& path) const {
    // Extra keys become columns (the union over all records, in first-seen order).
    std::vector<std::string> extra_keys;
    for (const Record& r : records_) {
        for (auto& [k, v] : r.extra.items()) {
            if (std::find(extra_keys.begin(), extra_keys.end(), k) == extra_keys.end())
                extra_keys.push_back(k);
        }
    }
    std::ostringstream s;
    s << "area,input,operation,variant,name,value,unit,median_s,runs,reference,reference_value,"
         "reference_median_s,ratio";
    for (auto& k : extra_keys) s << "," << csv_field(k);
    s << "\n" << std::setprecision(9);
    for (const Record& r : records_) {
        s << csv_field(r.area) << "," << csv_field(r.input) << "," << csv_field(r.operation)
          << "," << csv_field(r.variant) << "," << csv_field(r.measured.name) << ","
          << r.measured.value << "," << r.measured.unit << "," << r.measured.timing.median_s
          << "," << r.measured.timing.runs << ",";
        if (r.reference) {
            s << csv_field(r.reference->name) << "," << r.reference->value << ","
              << r.reference->timing.median_s << "," << r.ratio().value_or(0);
        } else {
            s << ",,,";
        }
        for (auto& k : extra_keys) {
            s << ",";
            if (r.extra.contains(k)) {
                const auto& v = r.extra[k];
                s << csv_field(v.is_string() ? v.get<std::string>() : v.dump());
            }
        }
        s << "\n";
    }
    std::string text = s.str();
    return write_file_atomic(path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()),
                                             text.size()));
}

}  // namespace imgtool::bench
