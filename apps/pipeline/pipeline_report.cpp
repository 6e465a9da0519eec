// The pipeline's table and JSON (see pipeline_report.hpp).
#include "apps/pipeline/pipeline_report.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/pipeline/error_map.hpp"

namespace imgtool::pipeline {

namespace {

// Characters on screen of a UTF-8 string (continuation bytes do not count).
std::size_t display_width(const std::string& s) {
    std::size_t n = 0;
    for (unsigned char c : s) n += (c & 0xC0) != 0x80;
    return n;
}

std::string pad(const std::string& s, std::size_t width, bool right) {
    const std::size_t w = display_width(s);
    if (w >= width) return s;
    const std::string fill(width - w, ' ');
    return right ? fill + s : s + fill;
}

std::string fixed(double v, int digits) { return format_fixed(v, digits); }
nlohmann::json number(double v) { return json_number(v); }

}  // namespace

std::string format_fixed(double v, int digits) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    if (std::isnan(v)) return "nan";
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}

// Finite numbers as they are; +inf (identical images) as "inf", which JSON lacks (as `imgtool
// compare` and `imgtool quantize` write it).
nlohmann::json json_number(double v) {
    if (std::isfinite(v)) return v;
    if (std::isnan(v)) return nullptr;
    return v > 0 ? "inf" : "-inf";
}

std::string format_columns(const std::vector<std::string>& head,
                           const std::vector<std::vector<std::string>>& cells) {
    std::vector<std::size_t> width(head.size());
    for (std::size_t c = 0; c < head.size(); ++c) {
        width[c] = display_width(head[c]);
        for (const auto& row : cells)
            if (c < row.size()) width[c] = std::max(width[c], display_width(row[c]));
    }
    std::ostringstream out;
    auto line = [&](const std::vector<std::string>& row) {
        for (std::size_t c = 0; c < row.size(); ++c) {
            const bool last = c + 1 == row.size();
            out << (c ? "  " : "") << (last ? row[c] : pad(row[c], width[c], c > 0));
        }
        out << "\n";
    };
    line(head);
    for (const auto& row : cells) line(row);
    return out.str();
}

int PipelineReport::failed() const {
    int n = 0;
    for (const CodecRecord& r : rows) n += !r.ok();
    return n;
}

void print_table(const PipelineReport& rep) {
    std::ostringstream out;
    out << "input   " << rep.input << ": " << rep.source;  // an image's source names its size
    if (rep.scene)
        out << ", " << rep.width << "x" << rep.height << ", rendered in "
            << fixed(rep.render_s * 1e3, 1) << " ms";
    out << "\noutput  " << rep.out_dir;
    if (rep.scene)
        out << " (render.exr: the linear float render; render.png: the 8-bit sRGB input of the "
               "codecs)";
    out << "\n";
    const std::vector<std::string> head = {"codec",     "bytes",    "bpp",    "PSNR dB", "SSIM",
                                           "ΔE00 mean", "ΔE00 max", "enc ms", "dec ms",  "status"};
    std::vector<std::vector<std::string>> cells;
    for (const CodecRecord& r : rep.rows) {
        if (!r.ok()) {
            std::vector<std::string> row(head.size(), "-");
            row[0] = r.codec;
            row.back() = "error (" + r.failed_stage + "): " + r.error->message;
            cells.push_back(row);
            continue;
        }
        cells.push_back({r.codec, std::to_string(r.coded.size()), fixed(r.bits_per_pixel, 3),
                         fixed(r.psnr_db, 2), fixed(r.ssim, 4), fixed(r.delta_e_mean, 3),
                         fixed(r.delta_e_max, 2), fixed(r.encode_s * 1e3, 1),
                         fixed(r.decode_s * 1e3, 1), r.exact ? "ok, exact" : "ok"});
    }
    out << format_columns(head, cells);
    out << "error maps: ΔE00 (CIEDE2000) per pixel, 0 black, 1 dark blue, 2 purple, 4 crimson, 8 "
           "orange, "
           "16+ pale yellow";
    if (!rep.legend.empty()) out << " (" << rep.legend << ")";
    out << "\n";
    std::cout << out.str();
}

nlohmann::json to_json(const PipelineReport& rep) {
    nlohmann::json ramp = nlohmann::json::array();
    for (const RampStop& s : kErrorRamp) ramp.push_back({{"delta_e00", s.delta_e}, {"rgb", s.rgb}});
    nlohmann::json j{
        {"input", rep.input},
        {"source", rep.source},
        {"scene", rep.scene},
        {"width", rep.width},
        {"height", rep.height},
        {"channels", rep.channels},
        {"out", rep.out_dir},
        {"error_map",
         {{"metric",
           "CIEDE2000 per pixel, piecewise linear between the stops, clamped at the last"},
          {"ramp", ramp},
          {"legend", rep.legend}}}};
    if (rep.scene) {
        j["renderer"] = rep.renderer;
        j["render_exr"] = rep.render_exr;
        j["render_png"] = rep.render_png;
        j["render_ms"] = rep.render_s * 1e3;
    }
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t i = 0; i < rep.rows.size(); ++i) {
        const CodecRecord& r = rep.rows[i];
        nlohmann::json row{{"codec", r.codec}, {"description", r.description}};
        if (!r.ok()) {
            row["status"] = "error";
            row["stage"] = r.failed_stage;
            row["error"] = {{"kind", to_string(r.error->kind)}, {"message", r.error->message}};
            rows.push_back(row);
            continue;
        }
        const RowFiles& f = rep.files[i];
        row["status"] = "ok";
        row["file"] = f.coded;
        row["bytes"] = r.coded.size();
        row["bits_per_pixel"] = r.bits_per_pixel;
        row["psnr_db"] = number(r.psnr_db);
        row["ssim"] = r.ssim;
        row["delta_e00_mean"] = r.delta_e_mean;
        row["delta_e00_p95"] = r.delta_e_p95;
        row["delta_e00_max"] = r.delta_e_max;
        row["exact"] = r.exact;
        row["encode_ms"] = r.encode_s * 1e3;
        row["decode_ms"] = r.decode_s * 1e3;
        row["decoded"] = f.decoded;
        row["error_map"] = f.error_map;
        rows.push_back(row);
    }
    j["rows"] = rows;
    j["failed"] = rep.failed();
    return j;
}

}  // namespace imgtool::pipeline
