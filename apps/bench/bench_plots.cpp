// The plots of `bench all` (see bench_plots.hpp).
#include "apps/bench/bench_plots.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "apps/bench/rd_curves.hpp"
#include "apps/svg_plot.hpp"

namespace imgtool::bench {

namespace {

using cli::Plot;
using cli::PlotPoint;
using cli::PlotSeries;

const Report* report_of(const std::vector<AreaResult>& areas, const std::string& name) {
    for (const AreaResult& a : areas)
        if (a.name == name && a.report && !a.report->records().empty()) return &*a.report;
    return nullptr;
}

double number(const Record& r, const char* key, double fallback = NAN) {
    return r.extra.contains(key) && r.extra[key].is_number() ? r.extra[key].get<double>() : fallback;
}

std::string word(const std::string& s, int n) {
    std::istringstream in(s);
    std::string w;
    for (int i = 0; i <= n; ++i)
        if (!(in >> w)) return "";
    return w;
}

// Means of (x, y) points per series and point key, both in first-seen order.
class MeanPoints {
public:
    void add(const std::string& series, const std::string& key, double x, double y) {
        if (!std::isfinite(x) || !std::isfinite(y)) return;
        if (!series_.count(series)) order_.push_back(series);
        auto& s = series_[series];
        if (!s.sums.count(key)) s.keys.push_back(key);
        auto& m = s.sums[key];
        m.x += x, m.y += y, ++m.n;
    }
    // One series per name (in `names` order when given, else first-seen), points labelled by key.
    std::vector<PlotSeries> series(bool line, bool labels, const std::vector<std::string>& names = {}) const {
        std::vector<PlotSeries> out;
        for (const std::string& name : names.empty() ? order_ : names) {
            const auto it = series_.find(name);
            if (it == series_.end()) continue;
            PlotSeries s;
            s.name = name;
            s.line = line;
            for (const std::string& key : it->second.keys) {
                const auto& m = it->second.sums.at(key);
                s.points.push_back({m.x / m.n, m.y / m.n, labels ? key : ""});
            }
            out.push_back(std::move(s));
        }
        return out;
    }
    bool empty() const { return order_.empty(); }

private:
    struct Sum {
        double x = 0, y = 0;
        int n = 0;
    };
    struct Series {
        std::vector<std::string> keys;
        std::map<std::string, Sum> sums;
    };
    std::map<std::string, Series> series_;
    std::vector<std::string> order_;
};

// rd.svg: the JPEG coders' rate-distortion curves, through rd_plot_svg (the lossy bench's plot).
std::optional<PlotFile> rd_plot(const Report& report) {
    std::string sub;
    MeanPoints mean;
    for (const Record& r : report.records()) {
        if (r.input == "mean" || r.operation != "encode") continue;
        if (sub.empty()) sub = word(r.variant, 1);
        if (word(r.variant, 1) != sub) continue;
        const std::string q = word(r.variant, 0), mode = word(r.variant, 2);
        const char* ours = mode == "optimize" ? "imgtool --optimize" : mode == "rdo" ? "imgtool --rdo" : "imgtool";
        const char* theirs = mode == "optimize" ? "libjpeg -optimize" : "turbojpeg";
        mean.add(ours, q, number(r, "bits_per_pixel"), number(r, "psnr_rgb"));
        if (mode != "rdo") mean.add(theirs, q, number(r, "reference_bits_per_pixel"), number(r, "reference_psnr_rgb"));
    }
    if (mean.empty()) return std::nullopt;
    std::vector<RdCurve> curves;
    for (const PlotSeries& s : mean.series(true, false, {"turbojpeg", "libjpeg -optimize", "imgtool",
                                                         "imgtool --optimize", "imgtool --rdo"})) {
        RdCurve c{s.name, {}};
        for (const PlotPoint& p : s.points) c.points.push_back({p.x, p.y});
        curves.push_back(std::move(c));
    }
    return PlotFile{"rd.svg", rd_plot_svg(curves, "JPEG rate-distortion, " + sub + " (mean over the images)")};
}

// aa.svg: one panel per scene (three to a row), each with the jitter sample counts and the
// adaptive thresholds as two curves of render time against RMSE, log-log (points labelled by
// spp or threshold); the other modes are single points and stay in the table.
std::optional<PlotFile> aa_plot(const Report& report) {
    std::vector<std::string> scenes;
    std::map<std::string, MeanPoints> per_scene;
    for (const Record& r : report.records()) {
        if (r.operation != "render") continue;
        const std::size_t slash = r.variant.find('/');
        const std::string mode = r.variant.substr(0, slash);
        if (mode != "jitter" && mode != "adaptive") continue;
        if (!per_scene.count(r.input)) scenes.push_back(r.input);
        per_scene[r.input].add(mode, r.variant.substr(slash + 1), r.measured.value, number(r, "rmse_vs_reference"));
    }
    if (scenes.empty()) return std::nullopt;
    const int panel_w = 480, panel_h = 340, columns = std::min<int>(3, int(scenes.size()));
    const int rows = (int(scenes.size()) + columns - 1) / columns;
    const int total_w = columns * panel_w, total_h = rows * panel_h;
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << total_w << "\" height=\"" << total_h
      << "\" viewBox=\"0 0 " << total_w << " " << total_h << "\">\n";
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        Plot p;
        p.title = scenes[i] + ": jitter (spp) and adaptive (threshold)";
        p.x = {"render time (ms)", true, {}, {}};
        p.y = {"RMSE vs reference", true, {}, {}};
        p.series = per_scene[scenes[i]].series(true, true, {"jitter", "adaptive"});
        p.width = panel_w;
        p.height = panel_h;
        s << "<g transform=\"translate(" << int(i) % columns * panel_w << "," << int(i) / columns * panel_h << ")\">\n"
          << cli::plot_svg(p) << "</g>\n";
    }
    s << "</svg>\n";
    return PlotFile{"aa.svg", s.str()};
}

std::optional<PlotFile> quantize_plot(const Report& report) {
    std::string dither;
    for (const Record& r : report.records()) {
        const std::string d = r.operation.substr(r.operation.find('/') + 1);
        if (dither.empty() || d == "none") dither = d;
    }
    MeanPoints points;
    for (const Record& r : report.records()) {
        if (r.input == "mean" || r.input == "target") continue;
        const auto slash = r.operation.find('/');
        if (r.operation.substr(slash + 1) != dither) continue;
        const std::string colors = r.operation.substr(0, slash);
        const std::string name = r.measured.name == "imgtool" ? r.variant : "libimagequant " + r.variant;
        points.add(name, colors, std::stod(colors), r.measured.value);
    }
    if (points.empty()) return std::nullopt;
    Plot p;
    p.title = "Colour quantization: PSNR vs palette size, dither " + dither;
    p.x = {"colours", true, {}, {}};
    p.y = {"PSNR (dB)", false, {}, {}};
    p.series = points.series(true, false);
    return PlotFile{"quantize.svg", cli::plot_svg(p)};
}

// sim.svg: the spring's position error against dt per integrator.
std::optional<PlotFile> sim_plot(const Report& report) {
    MeanPoints points;
    for (const Record& r : report.records())
        points.add(r.variant, r.input, number(r, "dt"), number(r, "spring_err_m"));
    if (points.empty()) return std::nullopt;
    Plot p;
    p.title = "Integrators: mass on a spring, max position error over 10 s";
    p.x = {"step dt (s)", true, {}, {}};
    p.y = {"max position error (m)", true, {}, {}};
    p.series = points.series(true, false);
    return PlotFile{"sim.svg", cli::plot_svg(p)};
}

// lossless.svg: see lossless_plot_svg.
std::optional<PlotFile> lossless_plot(const Report& report) {
    bool any = false;
    for (const Record& r : report.records()) any = any || r.operation == "encode";
    if (!any) return std::nullopt;
    return PlotFile{"lossless.svg", lossless_plot_svg(report)};
}

}  // namespace

std::vector<PlotFile> summary_plots(const std::vector<AreaResult>& areas) {
    struct Source {
        const char* area;
        std::optional<PlotFile> (*plot)(const Report&);
    };
    const Source sources[] = {{"codec-lossy", rd_plot}, {"render", aa_plot}, {"quantize", quantize_plot},
                              {"sim", sim_plot},        {"codec-lossless", lossless_plot}};
    std::vector<PlotFile> files;
    for (const Source& s : sources) {
        if (const Report* r = report_of(areas, s.area))
            if (auto f = s.plot(*r)) files.push_back(std::move(*f));
    }
    return files;
}

std::string lossless_plot_svg(const Report& report) {
    // Which rows: per-kind means when present, else the overall means, else every image.
    bool kind_means = false, mean = false;
    std::vector<std::string> kinds;  // the panel rows, in first-seen order
    for (const Record& r : report.records()) {
        if (r.input.rfind("mean ", 0) == 0) {
            kind_means = true;
            if (std::find(kinds.begin(), kinds.end(), r.input) == kinds.end()) kinds.push_back(r.input);
        }
        mean = mean || r.input == "mean";
    }
    if (!kind_means) kinds = {mean ? "mean" : ""};
    const char* const kOurs = "imgtool chains and presets";
    const char* const kTheirs = "reference coders";
    auto panel = [&](const std::string& op, const std::string& rows) {
        MeanPoints points;
        for (const Record& r : report.records()) {
            if (r.operation != op || (!rows.empty() && r.input != rows)) continue;
            points.add(r.measured.name == "imgtool" ? kOurs : kTheirs, r.variant, r.measured.value,
                       number(r, "bits_per_pixel"));
        }
        std::vector<PlotSeries> series = points.series(false, true, {kOurs, kTheirs});
        // A preset codes exactly as the chain it picked (`lossless` = `diff+huffman` on a photo):
        // one marker labelled with both names instead of two labels printed over each other
        // (same bpp, speeds within a factor 1.4, i.e. the noise of a shared machine).
        for (PlotSeries& s : series) {
            std::vector<PlotPoint> merged;
            for (const PlotPoint& p : s.points) {
                auto same = std::find_if(merged.begin(), merged.end(), [&](const PlotPoint& q) {
                    return std::abs(q.y - p.y) < 0.0005 && std::abs(std::log(q.x / p.x)) < 0.35;
                });
                if (same == merged.end()) {
                    merged.push_back(p);
                } else {
                    same->label += " = " + p.label;
                }
            }
            s.points = std::move(merged);
        }
        const std::string kind = rows == "mean photo"       ? "photographs"
                                 : rows == "mean synthetic" ? "synthetic images"
                                 : rows.rfind("mean ", 0) == 0 ? rows.substr(5)
                                 : rows == "mean"           ? "all images"
                                                            : "per image";
        Plot p;
        p.title = "Lossless, " + kind + ": size vs " + op + " speed (one thread)";
        p.x = {op + " speed (MP/s, megapixels per second)", true, {}, {}};
        // Linear from 0 (a log axis pads to whole decades here, 1-100, and wastes the panel).
        p.y = {rows.empty() ? "bits per pixel" : "bits per pixel (mean over the images)", false, 0.0, {}};
        p.series = std::move(series);
        p.width = 800;
        p.height = 500;
        return p;
    };
    // Panels: one row per kind of input, encode left and decode right.
    const int panel_w = 800, panel_h = 500;
    const int total_w = 2 * panel_w, total_h = panel_h * int(kinds.size());
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << total_w << "\" height=\"" << total_h
      << "\" viewBox=\"0 0 " << total_w << " " << total_h << "\">\n";
    for (std::size_t row = 0; row < kinds.size(); ++row) {
        for (int col = 0; col < 2; ++col) {
            s << "<g transform=\"translate(" << col * panel_w << "," << int(row) * panel_h << ")\">\n"
              << cli::plot_svg(panel(col == 0 ? "encode" : "decode", kinds[row])) << "</g>\n";
        }
    }
    s << "</svg>\n";
    return s.str();
}

std::string aa_plot_svg(const Report& report) {
    auto p = aa_plot(report);
    return p ? p->svg : cli::plot_svg(Plot{});
}

}  // namespace imgtool::bench
