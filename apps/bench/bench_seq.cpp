// The sequence bench: one record per mode and operation, with the per-frame errors as extras.
// Each mode is a coder run through measure_codec (harness.hpp) on all frames: encode =
// encode_sequence of every frame, decode = decode_sequence of the container; the errors are
// those of each decoded frame against its original.
#include "apps/bench/bench_seq.hpp"

#include <memory>

#include "apps/bench/inputs.hpp"
#include "apps/cli.hpp"
#include "codec/lossless/sequence.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::bench {

namespace {

CoderPair sequence_coder(const codec::SequenceOptions& o) {
    auto bytes = std::make_shared<Bytes>();
    auto frames = std::make_shared<std::vector<Image>>();
    CoderPair c;
    c.encode = [o, bytes](std::span<const ConstImageView> in) -> Result<std::size_t> {
        auto r = codec::encode_sequence(in, o);
        if (!r) return r.error();
        *bytes = std::move(*r);
        return bytes->size();
    };
    c.decode = [bytes, frames]() -> Result<std::vector<ConstImageView>> {
        auto r = codec::decode_sequence(*bytes);
        if (!r) return r.error();
        *frames = std::move(*r);
        std::vector<ConstImageView> views;
        for (const Image& f : *frames) views.push_back(f.view());
        return views;
    };
    c.coded = [bytes] { return std::span<const std::uint8_t>(*bytes); };
    return c;
}

}  // namespace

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
        auto m = measure_codec(views, sequence_coder(o), {options.timing, true, false, {}});
        if (!m) return m.error();
        nlohmann::json errors = nlohmann::json::array();
        for (const FrameFigures& f : m->frames) errors.push_back(f.max_abs_error);
        for (auto [op, t] : {std::pair{"encode", m->encode}, std::pair{"decode", *m->decode}}) {
            Record r;
            r.area = "seq";
            r.input = std::to_string(frames.size()) + " frames";
            r.operation = op;
            r.variant = std::string(codec::to_string(mode));
            r.measured = {"imgtool", "MP/s", mp / t.median_s, t};
            r.extra = {{"bits_per_pixel", m->bits_per_pixel},
                       {"step", mode == codec::TemporalMode::lossless ? 0 : options.step},
                       {"keyframe_interval", options.keyframe_interval},
                       {"max_abs_error", m->max_abs_error},
                       {"max_abs_error_per_frame", errors}};
            report.add(std::move(r));
        }
    }
    return report;
}

}  // namespace imgtool::bench
