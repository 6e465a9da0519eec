// Sequence analysis: encode, decode, compare per frame.
#include "apps/seq_report.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>

#include "color/core/metrics.hpp"

namespace imgtool::cli {

Result<SequenceReport> analyse_sequence(const std::vector<Image>& frames,
                                        const codec::SequenceOptions& options) {
    std::vector<ConstImageView> views;
    for (const Image& f : frames) views.push_back(f.view());
    SequenceReport r;
    r.options = options;
    auto t0 = std::chrono::steady_clock::now();
    auto bytes = codec::encode_sequence(views, options);
    if (!bytes) return bytes.error();
    auto t1 = std::chrono::steady_clock::now();
    r.bytes = std::move(*bytes);
    auto info = codec::read_sequence_info(r.bytes);
    if (!info) return info.error();
    auto decoded = codec::decode_sequence(r.bytes);
    if (!decoded) return decoded.error();
    auto t2 = std::chrono::steady_clock::now();
    r.encode_seconds = std::chrono::duration<double>(t1 - t0).count();
    r.decode_seconds = std::chrono::duration<double>(t2 - t1).count();
    for (std::size_t i = 0; i < frames.size(); ++i) {
        auto st = error_stats(frames[i].view(), (*decoded)[i].view());
        if (!st) return st.error();
        r.frames.push_back({info->frames[i].keyframe, info->frames[i].bytes, st->max_abs_error,
                            st->psnr_db, st->mse});
    }
    const double pixels = double(frames[0].width()) * frames[0].height() * double(frames.size());
    r.bits_per_pixel = 8.0 * double(r.bytes.size()) / pixels;
    return r;
}

nlohmann::json to_json(const SequenceReport& r) {
    nlohmann::json frames = nlohmann::json::array();
    double worst = 0;
    for (const FrameReport& f : r.frames) {
        worst = std::max(worst, f.max_abs_error);
        frames.push_back({{"keyframe", f.keyframe},
                          {"bytes", f.bytes},
                          {"max_abs_error", f.max_abs_error},
                          {"psnr_db", std::isinf(f.psnr_db) ? nlohmann::json("inf")
                                                            : nlohmann::json(f.psnr_db)}});
    }
    return {{"mode", std::string(codec::to_string(r.options.mode))},
            {"step", r.options.step},
            {"keyframe_interval", r.options.keyframe_interval},
            {"file_bytes", r.bytes.size()},
            {"bits_per_pixel", r.bits_per_pixel},
            {"max_abs_error", worst},
            {"encode_seconds", r.encode_seconds},
            {"decode_seconds", r.decode_seconds},
            {"frames", frames}};
}

void print_sequence_table(const SequenceReport& r, std::ostream& out) {
    out << codec::to_string(r.options.mode) << ", keyframe every " << r.options.keyframe_interval
        << (r.options.mode == codec::TemporalMode::lossless
                ? std::string()
                : ", step " + std::to_string(r.options.step))
        << ": " << r.bytes.size() << " bytes, " << std::fixed << std::setprecision(3)
        << r.bits_per_pixel << " bits/pixel\n";
    out << "frame  type      bytes  maxerr   PSNR dB\n";
    for (std::size_t i = 0; i < r.frames.size(); ++i) {
        const FrameReport& f = r.frames[i];
        out << std::setw(5) << i << "  " << (f.keyframe ? "key  " : "delta") << std::setw(10)
            << f.bytes << std::setw(8) << std::setprecision(0) << f.max_abs_error << std::setw(10)
            << (std::isinf(f.psnr_db) ? std::string("inf")
                                      : (std::ostringstream() << std::setprecision(2)
                                                              << std::fixed << f.psnr_db)
                                            .str())
            << "\n";
    }
}

}  // namespace imgtool::cli
