// The capability rows of `bench all` and summary.md (see bench_summary.hpp). One rule per area
// says which records are a capability (aggregate rows — "mean", "target" — and the reference
// coders' own rows are left out: their figures appear as the references of ours), what the
// capability is called, and which figures of merit go beside the speed.
#include "apps/bench/bench_summary.hpp"

#include <cmath>
#include <ctime>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>
#include <thread>

namespace imgtool::bench {

namespace {

std::optional<double> extra_number(const Record& r, const char* key) {
    if (!r.extra.contains(key) || !r.extra[key].is_number()) return std::nullopt;
    return r.extra[key].get<double>();
}

// A figure of merit shown beside a capability: its label and how a record gives it.
struct Figure {
    const char* label;
    std::function<std::optional<double>(const Record&)> get;
};
Figure extra(const char* label, const char* key) {
    return {label, [key](const Record& r) { return extra_number(r, key); }};
}
Figure ours_ms(const char* label) {
    return {label, [](const Record& r) { return std::optional(r.measured.timing.median_s * 1e3); }};
}
Figure reference_ms(const char* label) {
    return {label, [](const Record& r) {
                return r.reference ? std::optional(r.reference->timing.median_s * 1e3) : std::nullopt;
            }};
}

// The capability a record measures; "" leaves the record out of the summary.
using Label = std::function<std::string(const Record&)>;
struct Rule {
    const char* area;
    Label label;
    std::vector<Figure> figures;
};

// "mean", and the per-kind means of the lossless bench ("mean photo", "mean synthetic").
bool aggregate(const Record& r) { return r.input.rfind("mean", 0) == 0 || r.input == "target"; }

std::string word(const std::string& s, int n) {  // the n-th space-separated word, or ""
    std::istringstream in(s);
    std::string w;
    for (int i = 0; i <= n; ++i)
        if (!(in >> w)) return "";
    return w;
}

std::string pretty(const std::map<std::string, std::string>& names, const std::string& key) {
    const auto it = names.find(key);
    return it == names.end() ? key : it->second;
}

std::string subsampling_name(const std::string& s) {
    return s.size() == 3 ? std::string(1, s[0]) + ":" + s[1] + ":" + s[2] : s;
}

const std::map<std::string, std::string> kFormats = {
    {"png", "PNG"},  {"jpeg", "JPEG"}, {"tiff", "TIFF"}, {"openexr", "OpenEXR"}, {"exr", "OpenEXR"},
    {"pnm", "PPM"},  {"bmp", "BMP"},   {"hdr", "Radiance HDR"}};
const std::map<std::string, std::string> kColorTargets = {
    {"linear", "sRGB8 → linear sRGB"}, {"xyz", "sRGB8 → XYZ"}, {"lab", "sRGB8 → L*a*b*"}};
const std::map<std::string, std::string> kMethods = {
    {"kmeans", "k-means"}, {"median-cut", "median cut"}, {"octree", "octree"}, {"popularity", "popularity"}};
const std::map<std::string, std::string> kDithers = {
    {"fs", "Floyd–Steinberg"}, {"bayer4", "Bayer 4×4"}, {"bayer8", "Bayer 8×8"}};
const std::map<std::string, std::string> kIntegrators = {
    {"euler", "explicit Euler"}, {"symplectic", "symplectic Euler"}, {"rk4", "RK4"}};
const std::map<std::string, std::string> kJpegModes = {
    {"", ""}, {"optimize", ", optimized Huffman tables"}, {"rdo", ", trellis quantization (rdo)"}};
const std::map<std::string, std::string> kBdModes = {
    {"std", "standard tables"}, {"optimize", "optimized tables"}, {"rdo", "trellis (rdo)"}};

const std::vector<Rule>& rules() {
    static const std::vector<Rule> table = {
        {"io", [](const Record& r) { return pretty(kFormats, r.variant) + " " + r.operation; },
         {extra("bits/pixel", "bits_per_pixel")}},
        {"color",
         [](const Record& r) {
             const std::string threads = r.variant.substr(0, r.variant.find('t'));
             return pretty(kColorTargets, r.operation) + ", " + threads + (threads == "1" ? " thread" : " threads");
         },
         {extra("max error", "err"), extra("reference max error", "ref_err")}},
        {"codec-lossless",
         [](const Record& r) -> std::string {
             if (aggregate(r) || r.measured.name != "imgtool") return "";
             return (r.variant == "lossless" ? std::string("lossless preset") : r.variant) + " " + r.operation;
         },
         {extra("bits/pixel", "bits_per_pixel"), extra("reference bits/pixel", "reference_bits_per_pixel")}},
        // JPEG: quality 75 (the other qualities are in codec-lossy.csv and rd.svg) and BD-rates.
        {"codec-lossy",
         [](const Record& r) -> std::string {
             if (aggregate(r)) return "";
             if (r.operation == "bd-rate")
                 return "JPEG BD-rate " + subsampling_name(word(r.variant, 0)) + ", " +
                        pretty(kBdModes, word(r.variant, 1)) + " vs libjpeg -optimize";
             if (word(r.variant, 0) != "q75") return "";
             return "JPEG " + r.operation + " q75 " + subsampling_name(word(r.variant, 1)) +
                    pretty(kJpegModes, word(r.variant, 2));
         },
         {extra("bits/pixel", "bits_per_pixel"), extra("PSNR dB", "psnr_rgb"), extra("SSIM", "ssim"),
          extra("reference bits/pixel", "reference_bits_per_pixel"), extra("reference PSNR dB", "reference_psnr_rgb")}},
        // The FFV1 rows are the reference of the lossless mode's rows, not a capability.
        {"seq",
         [](const Record& r) -> std::string {
             if (r.measured.name != "imgtool") return "";
             return "sequence " + r.variant + " " + r.operation + " (" + r.input + ")";
         },
         {extra("bits/pixel", "bits_per_pixel"), extra("max error", "max_abs_error"),
          extra("reference bits/pixel", "reference_bits_per_pixel")}},
        {"quantize",
         [](const Record& r) -> std::string {
             if (aggregate(r) || r.measured.name != "imgtool") return "";
             const auto slash = r.operation.find('/');
             const std::string dither = r.operation.substr(slash + 1);
             return pretty(kMethods, r.variant) + " " + r.operation.substr(0, slash) + " colours" +
                    (dither == "none" ? "" : ", " + pretty(kDithers, dither));
         },
         {ours_ms("ms"), reference_ms("reference ms"), extra("ΔE00", "delta_e00")}},
        {"render",
         [](const Record& r) -> std::string {
             if (r.operation == "primary") return "ray tracer primary rays, " + r.input + ", " + r.variant;
             return "ray tracer " + r.input + " " + r.variant + " (" + r.extra.value("size", "") + ")";
         },
         {extra("RMSE vs reference", "rmse_vs_reference"), extra("triangle tests/ray", "triangle_tests_per_ray")}},
        {"raster",
         [](const Record& r) -> std::string {
             if (r.operation == "fill" && r.input.find("quads") != std::string::npos)
                 return "rasterizer fill rate, " + r.variant;
             return "rasterizer " + word(r.input, 0) + " " + r.operation + " (" + word(r.input, 1) + " tri, " +
                    r.variant + ")";
         },
         {extra("frame ms", "frame_ms_median"), extra("llvmpipe frame ms", "llvmpipe_frame_ms_median"),
          extra("PSNR vs llvmpipe dB", "image_psnr_db")}},
        {"sim", [](const Record& r) { return pretty(kIntegrators, r.variant) + " at dt=" + r.input.substr(3); },
         {extra("spring error m", "spring_err_m"), extra("projectile error m", "projectile_err_m"),
          extra("energy drift", "energy_drift")}},
        {"startup", [](const Record& r) { return r.operation + ": " + r.input; }, {extra("min ms", "min_ms")}},
    };
    return table;
}

const Rule* rule_for(const std::string& area) {
    for (const Rule& r : rules())
        if (area == r.area) return &r;
    return nullptr;
}

std::string cell(std::string s) {  // a Markdown table cell: '|' escaped, no newlines
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
    return out;
}

}  // namespace

std::string format_figure(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    const double a = std::abs(v);
    std::ostringstream s;
    if (a == 0) {
        s << "0";
    } else if (a >= 1e6) {
        s << std::setprecision(2) << std::scientific << v;
    } else if (a >= 100) {
        s << std::fixed << std::setprecision(0) << v;
    } else if (a >= 10) {
        s << std::fixed << std::setprecision(1) << v;
    } else if (a >= 1) {
        s << std::fixed << std::setprecision(2) << v;
    } else if (a >= 0.001) {
        s << std::setprecision(3) << v;
    } else {
        s << std::setprecision(2) << std::scientific << v;
    }
    return s.str();
}

nlohmann::json SummaryRow::to_json() const {
    nlohmann::json j{{"area", area},
                     {"capability", capability},
                     {"ours", {{"name", ours.name}, {"value", ours.value}, {"unit", ours.unit}}},
                     {"records", records}};
    if (reference) j["reference"] = {{"name", reference->name}, {"value", reference->value}, {"unit", reference->unit}};
    if (ratio) j["ratio"] = *ratio;
    nlohmann::json f = nlohmann::json::object();
    for (const auto& [label, value] : figures) f[label] = value;
    j["figures"] = f;
    return j;
}

std::vector<SummaryRow> summarize(const std::vector<AreaResult>& areas) {
    std::vector<SummaryRow> rows;
    for (const AreaResult& area : areas) {
        const Rule* rule = rule_for(area.name);
        if (!area.report || !rule) continue;
        // Records per capability (and reference: one capability may have several), in order.
        std::vector<std::string> order;
        std::map<std::string, std::pair<std::string, std::vector<const Record*>>> groups;
        for (const Record& r : area.report->records()) {
            const std::string label = rule->label(r);
            if (label.empty()) continue;
            const std::string key = label + '\x1f' + (r.reference ? r.reference->name : "");
            if (!groups.count(key)) order.push_back(key);
            groups[key].first = label;
            groups[key].second.push_back(&r);
        }
        for (const std::string& key : order) {
            const auto& [label, records] = groups[key];
            SummaryRow row;
            row.area = area.name;
            row.capability = label;
            row.records = int(records.size());
            std::vector<double> ours, theirs;
            for (const Record* r : records) {
                ours.push_back(r->measured.value);
                if (r->reference) theirs.push_back(r->reference->value);
            }
            row.ours = records.front()->measured;
            row.ours.value = median(ours);
            if (!theirs.empty()) {
                row.reference = *records.front()->reference;
                row.reference->value = median(theirs);
                if (row.reference->value != 0) row.ratio = row.ours.value / row.reference->value;
            }
            for (const Figure& f : rule->figures) {
                std::vector<double> values;
                for (const Record* r : records)
                    if (auto v = f.get(*r)) values.push_back(*v);
                if (!values.empty()) row.figures.emplace_back(f.label, median(values));
            }
            rows.push_back(std::move(row));
        }
    }
    return rows;
}

MachineInfo machine_info() {
    MachineInfo m;
    m.cores = std::thread::hardware_concurrency();
    m.cpu = "unknown";
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
            m.cpu = line.substr(line.find(':') + 1);
            m.cpu.erase(0, m.cpu.find_first_not_of(" \t"));
            break;
        }
    }
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    localtime_r(&now, &tm);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S %z", &tm);
    m.date = buf;
    return m;
}

std::string summary_table_markdown(const std::vector<SummaryRow>& rows) {
    std::ostringstream s;
    s << "| area | capability | ours | reference | ratio | figures |\n|---|---|---|---|---|---|\n";
    for (const SummaryRow& r : rows) {
        s << "| " << cell(r.area) << " | " << cell(r.capability) << " | "
          << cell(format_figure(r.ours.value) + " " + r.ours.unit) << " | ";
        if (r.reference) {
            s << cell(r.reference->name + " " + format_figure(r.reference->value) + " " + r.reference->unit);
        } else {
            s << "-";
        }
        s << " | " << (r.ratio ? format_figure(*r.ratio) : "-") << " | ";
        std::string figures;
        for (const auto& [label, value] : r.figures)
            figures += (figures.empty() ? "" : "; ") + label + " " + format_figure(value);
        s << cell(figures.empty() ? "-" : figures) << " |\n";
    }
    return s.str();
}

std::string summary_markdown(const std::vector<SummaryRow>& rows, const std::vector<AreaResult>& areas,
                             const SummaryContext& c) {
    std::ostringstream s;
    s << "# imgtool bench all\n\n"
      << "Machine: " << c.machine.cores << " cores (std::thread::hardware_concurrency), CPU " << c.machine.cpu
      << "; date " << c.machine.date << "; mode " << (c.quick ? "--quick" : "full (each area's defaults)")
      << (c.shard.empty() ? "" : "; shard " + c.shard) << "; total run time " << format_figure(c.total_seconds)
      << " s.\n\n"
      << "One row per capability; values are medians over the inputs (the `records` of AREA.csv that\n"
      << "the capability groups). ratio = ours / reference: above 1 is better for throughputs (MP/s,\n"
      << "Mrays/s, Mtri/s, Mfrag/s, Mpix/s) and PSNR (dB), below 1 is better for times (ms, ns).\n\n"
      << summary_table_markdown(rows) << "\n## Areas\n\n| area | records | time s | note |\n|---|---|---|---|\n";
    for (const AreaResult& a : areas) {
        s << "| " << a.name << " | " << (a.report ? std::to_string(a.report->records().size()) : "-") << " | "
          << format_figure(a.seconds) << " | "
          << cell(a.error ? "failed: " + a.error->describe() : a.note.empty() ? "-" : a.note)
          << " |\n";
    }
    return s.str();
}

}  // namespace imgtool::bench
