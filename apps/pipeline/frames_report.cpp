// The frames table and JSON of `imgtool pipeline --frames` (see frames_report.hpp).
#include "apps/pipeline/frames_report.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

#include "apps/pipeline/pipeline_report.hpp"

namespace imgtool::pipeline {

namespace {

// An error count as an integer when it is one (they are, for 8-bit samples).
std::string err(double v) { return format_fixed(v, v == std::floor(v) ? 0 : 2); }

std::string frame_list(const std::vector<int>& frames) {
    std::string s;
    for (int f : frames) s += (s.empty() ? "" : ", ") + std::to_string(f);
    return s;
}

std::string saved_percent(const FramesRecord& r) {
    if (!r.alone || r.alone->bytes == 0) return "-";  // negative: temporal coding costs more
    return format_fixed(100.0 * (1.0 - double(r.bytes) / double(r.alone->bytes)), 1) + "%";
}

// The per-frame rows of every codec: a header of frame numbers, then per codec its type
// (sequence codecs: K keyframe, D delta), bytes, max |error| and PSNR per frame.
void print_per_frame(const FramesReport& rep, std::ostringstream& out) {
    std::vector<std::string> head = {"codec", "frame"};
    for (int f = rep.first; f <= rep.last; ++f) head.push_back(std::to_string(f));
    head.push_back("");  // the unpadded last column
    std::vector<std::vector<std::string>> cells;
    for (const FramesRecord& r : rep.rows) {
        if (!r.ok()) continue;
        auto row = [&](const std::string& name, const std::string& what, auto cell) {
            std::vector<std::string> line = {name, what};
            for (const FrameResult& f : r.frames) line.push_back(cell(f));
            line.push_back("");
            cells.push_back(std::move(line));
        };
        if (r.sequence)
            row(r.codec, "type", [](const FrameResult& f) { return f.keyframe ? "K" : "D"; });
        row(r.sequence ? "" : r.codec, "bytes",
            [](const FrameResult& f) { return std::to_string(f.bytes); });
        row("", "maxerr", [](const FrameResult& f) { return err(f.max_abs_error); });
        row("", "PSNR", [](const FrameResult& f) { return format_fixed(f.psnr_db, 2); });
    }
    if (cells.empty()) return;
    // The empty last column keeps the frame columns right-aligned; its separator is trimmed.
    std::istringstream lines(format_columns(head, cells));
    out << "\nper frame (type K keyframe, D delta; bytes; max |error|; PSNR dB):\n";
    for (std::string line; std::getline(lines, line);) {
        while (!line.empty() && line.back() == ' ') line.pop_back();
        out << line << "\n";
    }
}

void print_analyses(const FramesReport& rep, std::ostringstream& out) {
    bool alone_head = false, bound_head = false, drift_head = false;
    for (const FramesRecord& r : rep.rows) {
        if (!r.ok() || !r.alone) continue;
        if (!alone_head) out << "\neach frame alone (what temporal coding saves):\n";
        alone_head = true;
        const double saved = 100.0 * (1.0 - double(r.bytes) / double(r.alone->bytes));
        out << "  " << r.codec << ": " << r.bytes << " bytes with temporal coding, "
            << r.alone->bytes << " alone, by " << r.alone->method << ": "
            << (saved >= 0 ? "saves " + format_fixed(saved, 1) + "%"
                           : "costs " + format_fixed(-saved, 1) + "% more")
            << "\n";
    }
    for (const FramesRecord& r : rep.rows) {
        if (!r.ok() || !r.bound) continue;
        if (!bound_head)
            out << "\nbound (closed loop: |error| ≤ floor(Q/2), the rounding of one quantized "
                   "difference; lossless: 0):\n";
        bound_head = true;
        const BoundCheck& b = *r.bound;
        out << "  " << r.codec << ": max |error| ≤ " << b.derivation << ": bound ≤ " << b.bound
            << (b.held ? " held on all frames" : " VIOLATED on frames " + frame_list(b.violations))
            << " (worst " << err(b.worst) << ", frame " << b.worst_frame << ")\n";
    }
    for (const FramesRecord& r : rep.rows) {
        if (!r.ok() || !r.drift) continue;
        if (!drift_head)
            out << "\ndrift (open loop: the decoder adds the quantized differences of the "
                   "original frames to its own reconstruction; the rounding errors add up until "
                   "a keyframe):\n";
        drift_head = true;
        const DriftReport& d = *r.drift;
        out << "  " << r.codec << ": max |error| per frame";
        for (const FrameResult& f : r.frames) out << " " << err(f.max_abs_error);
        out << "\n";
        for (const DriftSegment& s : d.segments) {
            out << "    keyframe " << s.keyframe << ": ";
            if (s.last < s.first) {
                out << "no delta frames\n";
                continue;
            }
            out << "frames " << s.first << ".." << s.last << " grow from " << err(s.from) << " to "
                << err(s.to) << " (" << (s.per_frame() >= 0 ? "+" : "")
                << format_fixed(s.per_frame(), 2) << " per frame, grew on " << s.rising << " of "
                << s.steps << " steps, peak " << err(s.peak) << ")\n";
        }
        out << "    above the closed loop's bound " << d.closed_loop_bound << " on "
            << d.frames_above_bound << " of " << r.frames.size() << " frames\n";
    }
}

}  // namespace

int FramesReport::failed() const {
    int n = 0;
    for (const FramesRecord& r : rows) n += !r.ok();
    return n;
}

void print_frames_table(const FramesReport& rep) {
    std::ostringstream out;
    out << "input   " << rep.input << ": " << rep.source << ", frames " << rep.first << ".."
        << rep.last << ", " << rep.width << "x" << rep.height << ", rendered in "
        << format_fixed(rep.render_s * 1e3, 1) << " ms; keyframe every " << rep.keyframe_interval
        << " frames\n";
    out << "output  " << rep.out_dir
        << " (frames/frameNNNN.png: the 8-bit sRGB renders the codecs "
           "code)\n";
    const std::vector<std::string> head = {
        "codec",   "bytes",  "bpp",    "PSNR dB",     "PSNR min", "PSNR max", "err mean",
        "err max", "enc ms", "dec ms", "alone bytes", "saved",    "status"};
    std::vector<std::vector<std::string>> cells;
    for (const FramesRecord& r : rep.rows) {
        if (!r.ok()) {
            std::vector<std::string> row(head.size(), "-");
            row[0] = r.codec;
            row.back() = "error (" + r.failed_stage + "): " + r.error->message;
            cells.push_back(row);
            continue;
        }
        cells.push_back({r.codec, std::to_string(r.bytes), format_fixed(r.bits_per_pixel, 3),
                         format_fixed(r.psnr_db, 2), format_fixed(r.psnr_min_db, 2),
                         format_fixed(r.psnr_max_db, 2), format_fixed(r.max_abs_error_mean, 2),
                         err(r.max_abs_error_max), format_fixed(r.encode_s * 1e3, 1),
                         format_fixed(r.decode_s * 1e3, 1),
                         r.alone ? std::to_string(r.alone->bytes) : "-", saved_percent(r),
                         r.max_abs_error_max == 0 ? "ok, exact" : "ok"});
    }
    out << format_columns(head, cells);
    out << "PSNR dB: of the mean squared error over all frames; min/max: of single frames; err: "
           "max |error| per frame, its mean and max; alone: every frame coded on its own\n";
    print_per_frame(rep, out);
    print_analyses(rep, out);
    std::cout << out.str();
}

nlohmann::json frames_to_json(const FramesReport& rep) {
    nlohmann::json j{{"input", rep.input},
                     {"scene", true},
                     {"renderer", rep.renderer},
                     {"source", rep.source},
                     {"width", rep.width},
                     {"height", rep.height},
                     {"channels", rep.channels},
                     {"frames",
                      {{"first", rep.first},
                       {"last", rep.last},
                       {"count", rep.last - rep.first + 1},
                       {"files", rep.frame_files}}},
                     {"keyframe_interval", rep.keyframe_interval},
                     {"out", rep.out_dir},
                     {"render_ms", rep.render_s * 1e3}};
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t i = 0; i < rep.rows.size(); ++i) {
        const FramesRecord& r = rep.rows[i];
        nlohmann::json row{{"codec", r.codec},
                           {"description", r.description},
                           {"kind", r.sequence ? "sequence" : "per-frame"}};
        if (!r.ok()) {
            row["status"] = "error";
            row["stage"] = r.failed_stage;
            row["error"] = {{"kind", to_string(r.error->kind)}, {"message", r.error->message}};
            rows.push_back(row);
            continue;
        }
        row["status"] = "ok";
        row["files"] = rep.files[i];
        row["bytes"] = r.bytes;
        row["bits_per_pixel"] = r.bits_per_pixel;
        row["psnr_db"] = json_number(r.psnr_db);
        row["psnr_db_min"] = json_number(r.psnr_min_db);
        row["psnr_db_max"] = json_number(r.psnr_max_db);
        row["max_abs_error_mean"] = r.max_abs_error_mean;
        row["max_abs_error_max"] = r.max_abs_error_max;
        row["encode_ms"] = r.encode_s * 1e3;
        row["decode_ms"] = r.decode_s * 1e3;
        nlohmann::json frames = nlohmann::json::array();
        nlohmann::json errors = nlohmann::json::array();
        for (const FrameResult& f : r.frames) {
            frames.push_back({{"frame", f.frame},
                              {"keyframe", f.keyframe},
                              {"bytes", f.bytes},
                              {"max_abs_error", f.max_abs_error},
                              {"psnr_db", json_number(f.psnr_db)}});
            errors.push_back(f.max_abs_error);
        }
        row["frames"] = frames;
        if (r.alone)
            row["alone"] = {
                {"method", r.alone->method},
                {"bytes", r.alone->bytes},
                {"saved_bytes", std::int64_t(r.alone->bytes) - std::int64_t(r.bytes)},
                {"saved_percent",
                 r.alone->bytes ? 100.0 * (1.0 - double(r.bytes) / double(r.alone->bytes)) : 0.0}};
        if (r.bound)
            row["bound"] = {{"bound", r.bound->bound},
                            {"derivation", r.bound->derivation},
                            {"held", r.bound->held},
                            {"worst", r.bound->worst},
                            {"worst_frame", r.bound->worst_frame},
                            {"violations", r.bound->violations}};
        if (r.drift) {
            nlohmann::json segments = nlohmann::json::array();
            for (const DriftSegment& s : r.drift->segments)
                segments.push_back({{"keyframe", s.keyframe},
                                    {"first", s.first},
                                    {"last", s.last},
                                    {"from", s.from},
                                    {"to", s.to},
                                    {"peak", s.peak},
                                    {"per_frame", s.per_frame()},
                                    {"rising", s.rising},
                                    {"steps", s.steps}});
            row["drift"] = {{"closed_loop_bound", r.drift->closed_loop_bound},
                            {"frames_above_bound", r.drift->frames_above_bound},
                            {"max_abs_error", errors},
                            {"segments", segments}};
        }
        rows.push_back(row);
    }
    j["rows"] = rows;
    j["failed"] = rep.failed();
    return j;
}

}  // namespace imgtool::pipeline
