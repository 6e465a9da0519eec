// The sequence bench: one record per mode and operation, with the per-frame errors as extras.
#include "apps/bench/bench_seq.hpp"

#include "apps/bench/inputs.hpp"
#include "apps/cli.hpp"
#include "apps/seq_report.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::bench {

Result<Report> run_seq_bench(const SeqBenchOptions& options) {
    auto files = expand_inputs(options.inputs);
    if (!files) return files.error();
    std::vector<Image> frames;
    for (const std::string& f : *files) {
        auto img = read_image(f);
        if (!img) return img.error();
        frames.push_back(std::move(*img));
    }
    std::vector<ConstImageView> views;
    for (const Image& f : frames) views.push_back(f.view());
    const double mp = double(frames[0].width()) * frames[0].height() * double(frames.size()) / 1e6;
    Report report;
    cli::Progress progress("bench seq", 3);
    for (codec::TemporalMode mode : {codec::TemporalMode::lossless,
                                     codec::TemporalMode::open_loop,
                                     codec::TemporalMode::closed_loop}) {
        progress.step(std::string(codec::to_string(mode)));
        codec::SequenceOptions o;
        o.mode = mode;
        o.step = options.step;
        o.keyframe_interval = options.keyframe_interval;
        auto analysed = cli::analyse_sequence(frames, o);
        if (!analysed) return analysed.error();
        nlohmann::json errors = nlohmann::json::array();
        double worst = 0;
        for (const auto& f : analysed->frames) {
            errors.push_back(f.max_abs_error);
            worst = std::max(worst, f.max_abs_error);
        }
        const std::vector<std::uint8_t>& bytes = analysed->bytes;
        Timing enc = time_operation([&] { (void)codec::encode_sequence(views, o); }, options.timing);
        Timing dec = time_operation([&] { (void)codec::decode_sequence(bytes); }, options.timing);
        for (auto [op, t] : {std::pair{"encode", enc}, std::pair{"decode", dec}}) {
            Record r;
            r.area = "seq";
            r.input = std::to_string(frames.size()) + " frames";
            r.operation = op;
            r.variant = std::string(codec::to_string(mode));
            r.measured = {"imgtool", "MP/s", mp / t.median_s, t};
            r.extra = {{"bits_per_pixel", analysed->bits_per_pixel},
                       {"step", mode == codec::TemporalMode::lossless ? 0 : options.step},
                       {"keyframe_interval", options.keyframe_interval},
                       {"max_abs_error", worst},
                       {"max_abs_error_per_frame", errors}};
            report.add(std::move(r));
        }
    }
    return report;
}

}  // namespace imgtool::bench
