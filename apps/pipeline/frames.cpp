// The codecs of `imgtool pipeline --frames` (see frames.hpp).
#include "apps/pipeline/frames.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include "apps/seq_report.hpp"
#include "codec/lossless/sequence.hpp"
#include "color/core/metrics.hpp"

namespace imgtool::pipeline {

namespace {

// The figures over the frames (frames.hpp): bytes, bpp, PSNR of the mean MSE, per-frame PSNR
// range, mean and maximum of the per-frame max |error|.
void summarise(FramesRecord& rec, const std::vector<Image>& frames) {
    double mse = 0, err_sum = 0;
    rec.psnr_min_db = std::numeric_limits<double>::infinity();
    rec.psnr_max_db = -std::numeric_limits<double>::infinity();
    rec.max_abs_error_max = 0;
    for (const FrameResult& f : rec.frames) {
        mse += f.mse;
        err_sum += f.max_abs_error;
        rec.max_abs_error_max = std::max(rec.max_abs_error_max, f.max_abs_error);
        rec.psnr_min_db = std::min(rec.psnr_min_db, f.psnr_db);
        rec.psnr_max_db = std::max(rec.psnr_max_db, f.psnr_db);
    }
    const double n = double(rec.frames.size());
    mse /= n;
    rec.psnr_db =
        mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
    rec.max_abs_error_mean = err_sum / n;
    const double pixels = double(frames[0].width()) * frames[0].height() * n;
    rec.bits_per_pixel = 8.0 * double(rec.bytes) / pixels;
}

std::vector<ConstImageView> views_of(const std::vector<Image>& frames) {
    std::vector<ConstImageView> v;
    for (const Image& f : frames) v.push_back(f.view());
    return v;
}

// The bytes of every frame alone with the matching intra coding (frames.hpp, "alone").
Result<AloneComparison> code_alone(const std::vector<Image>& frames,
                                   const codec::SequenceOptions& o) {
    AloneComparison a;
    if (o.mode == codec::TemporalMode::lossless) {
        a.method = "the lossless preset on each frame (one .itc file each)";
        auto spec = parse_codec_spec("lossless");
        if (!spec) return spec.error();
        const CodecRunner lossless = make_runner(*spec, 0);
        for (const Image& f : frames) {
            auto coded = lossless.encode(f.view());
            if (!coded) return coded.error();
            a.bytes += coded->size();
        }
        return a;
    }
    a.method =
        "keyframe interval 1 of the same mode and step (the codec has no lossy intra "
        "coding, so every frame becomes an exact lossless keyframe)";
    codec::SequenceOptions intra = o;
    intra.keyframe_interval = 1;
    const std::vector<ConstImageView> views = views_of(frames);
    auto coded = codec::encode_sequence(views, intra);
    if (!coded) return coded.error();
    a.bytes = coded->size();
    return a;
}

}  // namespace

std::optional<int> guaranteed_bound(const codec::SequenceOptions& o) {
    switch (o.mode) {
        case codec::TemporalMode::lossless:
            return 0;
        case codec::TemporalMode::closed_loop:
            return o.step / 2;  // ⌊Q/2⌋: the rounding of sequence.cpp quantize()
        case codec::TemporalMode::open_loop:
            return std::nullopt;
    }
    return std::nullopt;
}

BoundCheck check_bound(const std::vector<FrameResult>& frames, int bound, std::string derivation) {
    BoundCheck b;
    b.bound = bound;
    b.derivation = std::move(derivation);
    b.worst = -1;
    for (const FrameResult& f : frames) {
        if (f.max_abs_error > b.worst) {
            b.worst = f.max_abs_error;
            b.worst_frame = f.frame;
        }
        if (!(f.max_abs_error <= bound)) b.violations.push_back(f.frame);  // NaN violates too
    }
    b.held = b.violations.empty();
    return b;
}

DriftReport analyse_drift(const std::vector<FrameResult>& frames, int step) {
    DriftReport d;
    d.closed_loop_bound = step / 2;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const FrameResult& f = frames[i];
        d.frames_above_bound += f.max_abs_error > d.closed_loop_bound;
        if (f.keyframe || d.segments.empty()) {
            DriftSegment s;
            s.keyframe = f.frame;
            s.first = f.frame + 1;
            s.last = f.frame;  // no delta frame yet
            d.segments.push_back(s);
            if (f.keyframe) continue;
        }
        DriftSegment& s = d.segments.back();
        if (s.last < s.first) {
            s.from = s.peak = f.max_abs_error;
        } else {
            ++s.steps;
            s.rising += f.max_abs_error > s.to;
        }
        s.last = f.frame;
        s.to = f.max_abs_error;
        s.peak = std::max(s.peak, f.max_abs_error);
    }
    return d;
}

FramesRecord run_sequence_codec(const std::vector<Image>& frames, int first,
                                const CodecSpec& spec) {
    FramesRecord rec;
    rec.codec = spec.text;
    rec.extension = spec.extension();
    rec.description = spec.description();
    rec.sequence = true;
    auto fail = [&](const char* stage, Error e) {
        rec.failed_stage = stage;
        rec.error = std::move(e);
        return std::move(rec);
    };
    try {
        // Encode, decode the container, compare every frame (apps/seq_report.hpp).
        auto analysed = cli::analyse_sequence(frames, spec.sequence);
        if (!analysed) return fail("encode", analysed.error());
        rec.encode_s = analysed->encode_seconds;
        rec.decode_s = analysed->decode_seconds;
        rec.bytes = analysed->bytes.size();
        for (std::size_t i = 0; i < analysed->frames.size(); ++i) {
            const cli::FrameReport& f = analysed->frames[i];
            rec.frames.push_back(
                {first + int(i), f.keyframe, f.bytes, f.max_abs_error, f.psnr_db, f.mse});
        }
        rec.coded.push_back(std::move(analysed->bytes));
        summarise(rec, frames);
        const codec::SequenceOptions& o = spec.sequence;
        if (auto bound = guaranteed_bound(o)) {
            const std::string how = o.mode == codec::TemporalMode::lossless
                                        ? std::string("0 (exact differences)")
                                        : "floor(Q/2) = floor(" + std::to_string(o.step) +
                                              "/2) = " + std::to_string(*bound);
            rec.bound = check_bound(rec.frames, *bound, how);
        } else {
            rec.drift = analyse_drift(rec.frames, o.step);
        }
        auto alone = code_alone(frames, o);
        if (!alone) return fail("alone", alone.error());
        rec.alone = std::move(*alone);
    } catch (const std::exception& e) {
        return fail("encode",
                    make_error(ErrorKind::invalid_argument, std::string("exception: ") + e.what()));
    }
    return rec;
}

FramesRecord run_per_frame_codec(const std::vector<Image>& frames, int first,
                                 const CodecRunner& runner) {
    FramesRecord rec;
    rec.codec = runner.name;
    rec.extension = runner.extension;
    rec.description = runner.description + ", each frame alone";
    for (std::size_t i = 0; i < frames.size(); ++i) {
        // Encode, decode, compare, time (pipeline.hpp), without the ΔE00 map.
        CodecRecord one = run_codec(frames[i].view(), runner, false);
        if (one.ok()) {
            auto st = error_stats(frames[i].view(), one.decoded.view());
            if (!st) {
                one.error = st.error();
                one.failed_stage = "compare";
            } else {
                rec.frames.push_back({first + int(i), true, one.coded.size(), st->max_abs_error,
                                      st->psnr_db, st->mse});
            }
        }
        if (!one.ok()) {
            Error e = *one.error;
            e.message = "frame " + std::to_string(first + int(i)) + ": " + e.message;
            rec.error = std::move(e);
            rec.failed_stage = one.failed_stage;
            rec.coded.clear();
            rec.frames.clear();
            return rec;
        }
        rec.encode_s += one.encode_s;
        rec.decode_s += one.decode_s;
        rec.bytes += one.coded.size();
        rec.coded.push_back(std::move(one.coded));
    }
    summarise(rec, frames);
    return rec;
}

}  // namespace imgtool::pipeline
