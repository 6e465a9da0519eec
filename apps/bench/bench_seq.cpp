// The sequence bench: one record per mode and operation, with the per-frame errors as extras.
// Each mode is a coder run through measure_codec (harness.hpp) on all frames: encode =
// encode_sequence of every frame, decode = decode_sequence of the container; the errors are
// those of each decoded frame against its original. The reference row is FFV1 (libavcodec,
// reference_ffv1.hpp) on the same frames, its decode checked exact; it is left out when
// libavcodec was not found or the frames are not 8-bit grey; it is also the reference (and
// ratio) of the lossless mode's rows.
#include "apps/bench/bench_seq.hpp"

#include <memory>
#include <optional>

#include "apps/bench/inputs.hpp"
#include "apps/bench/reference_ffv1.hpp"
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
    const bool ffv1 = ffv1_available() && frames[0].channels() == 1 && frames[0].type() == SampleType::uint8;
    cli::Progress progress("bench seq", ffv1 ? 6 : 5);
    // FFV1 first: its figures are also the reference (and ratio) of the lossless mode's rows.
    std::optional<CodecMeasurement> ffv1_m;
    if (ffv1) {
        progress.step("ffv1");
        auto m = measure_codec(views, ffv1_coder(options.keyframe_interval), {options.timing, true, false, {}});
        if (!m) return make_error(m.error().kind, "reference ffv1: " + m.error().message);
        if (!m->exact) return make_error(ErrorKind::corrupt_data, "reference ffv1 did not decode the frames exactly");
        for (auto [op, t] : {std::pair{"encode", m->encode}, std::pair{"decode", *m->decode}}) {
            Record r;
            r.area = "seq";
            r.input = std::to_string(frames.size()) + " frames";
            r.operation = op;
            r.variant = "ffv1";
            r.measured = {"libavcodec", "MP/s", mp / t.median_s, t};
            r.extra = {{"bits_per_pixel", m->bits_per_pixel},
                       {"bytes", m->bytes},
                       {"step", 0},
                       {"keyframe_interval", options.keyframe_interval},
                       {"max_abs_error", m->max_abs_error}};
            report.add(std::move(r));
        }
        ffv1_m = std::move(*m);
    }
    // The modes, and the context coder in lossless mode: with temporal prediction, and with
    // every frame a keyframe (spatial only) for comparison.
    struct Variant {
        codec::TemporalMode mode;
        codec::SequenceCoder coder;
        bool spatial_only;
        std::string name;
    };
    const Variant variants[] = {
        {codec::TemporalMode::lossless, codec::SequenceCoder::fast, false, "lossless"},
        {codec::TemporalMode::lossless, codec::SequenceCoder::context, false, "lossless ctx"},
        {codec::TemporalMode::lossless, codec::SequenceCoder::context, true, "lossless ctx spatial-only"},
        {codec::TemporalMode::open_loop, codec::SequenceCoder::fast, false, "open-loop"},
        {codec::TemporalMode::closed_loop, codec::SequenceCoder::fast, false, "closed-loop"},
    };
    for (const Variant& v : variants) {
        const codec::TemporalMode mode = v.mode;
        progress.step(v.name);
        codec::SequenceOptions o;
        o.mode = mode;
        o.coder = v.coder;
        o.step = options.step;
        o.keyframe_interval = v.spatial_only ? 1 : options.keyframe_interval;
        auto m = measure_codec(views, sequence_coder(o), {options.timing, true, false, {}});
        if (!m) return m.error();
        nlohmann::json errors = nlohmann::json::array();
        for (const FrameFigures& f : m->frames) errors.push_back(f.max_abs_error);
        for (auto [op, t] : {std::pair{"encode", m->encode}, std::pair{"decode", *m->decode}}) {
            Record r;
            r.area = "seq";
            r.input = std::to_string(frames.size()) + " frames";
            r.operation = op;
            r.variant = v.name;
            r.measured = {"imgtool", "MP/s", mp / t.median_s, t};
            r.extra = {{"bits_per_pixel", m->bits_per_pixel},
                       {"step", mode == codec::TemporalMode::lossless ? 0 : options.step},
                       {"keyframe_interval", o.keyframe_interval},
                       {"coder", v.coder == codec::SequenceCoder::context ? "ctx" : "fast"},
                       {"max_abs_error", m->max_abs_error},
                       {"max_abs_error_per_frame", errors}};
            if (mode == codec::TemporalMode::lossless && ffv1_m) {
                const Timing& ref = std::string(op) == "encode" ? ffv1_m->encode : *ffv1_m->decode;
                r.reference = Measurement{"ffv1", "MP/s", mp / ref.median_s, ref};
                r.extra["reference_bits_per_pixel"] = ffv1_m->bits_per_pixel;
            }
            report.add(std::move(r));
        }
    }
    return report;
}

}  // namespace imgtool::bench
