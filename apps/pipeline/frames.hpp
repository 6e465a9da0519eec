// `imgtool pipeline SCENE --frames A:B`: the rendered frames coded by each codec of the list —
// the sequence codec (codec/lossless/sequence.hpp) on the whole run of frames, every other codec
// on each frame alone — with per-frame and per-codec figures and the two properties of the
// lossy temporal modes, measured:
//
//   bound  closed loop: the encoder predicts from the decoder's reconstruction, so a frame's
//          error is the rounding of its own quantized difference. sequence.cpp quantizes
//          d to q = sign(d)·⌊(|d| + ⌊Q/2⌋) / Q⌋ and reconstructs clamp(ref + q·Q, 0, 255), so
//          |d − q·Q| ≤ ⌊Q/2⌋ and clamping to the range of the original sample only brings the
//          value closer: max |error| ≤ ⌊Q/2⌋ on every frame (keyframes, lossless, 0). The
//          lossless mode's bound is 0.
//   drift  open loop: the encoder predicts from the ORIGINAL previous frame, the decoder adds
//          the quantized differences to its own reconstruction, so the rounding errors of the
//          successive frames add up until the next keyframe resets them. Per group of frames
//          (a keyframe and the deltas after it) the report gives the max |error| of the first
//          and last delta frame, the growth per frame between them, on how many frame-to-frame
//          steps it grew, and on how many frames it is above the closed loop's ⌊Q/2⌋.
//
// Figures over the frames of a codec:
//   bytes        the sequence container, or the sum of the per-frame files
//   bpp          8·bytes / (width·height·frames)
//   PSNR         10·log10(255² / MSE) with MSE the mean over all samples of all frames (the
//                PSNR of the run as one signal; +inf when every frame is exact), and the
//                smallest and largest per-frame PSNR (color/core/metrics.hpp)
//   max error    per frame the largest |decoded − original| over its samples; the mean and
//                the maximum of that over the frames
//   "alone"      sequence codecs: the bytes of coding every frame on its own with the matching
//                intra coding — seq:lossless against the `lossless` preset (the sequence codec's
//                keyframe coding) per frame as an .itc file; the lossy modes have no lossy intra
//                coding (keyframes are always the lossless preset), so against keyframe
//                interval 1 of the same mode and step, which codes every frame exactly.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "apps/pipeline/codec_spec.hpp"
#include "apps/pipeline/pipeline.hpp"
#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::pipeline {

struct FrameResult {
    int frame = 0;            // the scene's frame number
    bool keyframe = false;    // sequence codecs: coded on its own (every frame of the others)
    std::uint64_t bytes = 0;  // that frame's coded bytes (its record in the container)
    double max_abs_error = 0, psnr_db = 0, mse = 0;
};

// The guarantee of a temporal mode checked against the measured errors.
struct BoundCheck {
    int bound = 0;           // max |error| the mode guarantees
    std::string derivation;  // how, e.g. "⌊Q/2⌋ = ⌊8/2⌋"
    bool held = true;
    double worst = 0;
    int worst_frame = 0;
    std::vector<int> violations;  // frames above the bound
};

// Open-loop drift over one keyframe and the delta frames after it.
struct DriftSegment {
    int keyframe = 0;                   // its frame number
    int first = 0, last = -1;           // the delta frames (frame numbers); none when last < first
    double from = 0, to = 0, peak = 0;  // max |error| at first, at last, largest in between
    int rising = 0, steps = 0;          // frame-to-frame steps, and those where it grew
    double per_frame() const { return last > first ? (to - from) / double(last - first) : 0; }
};

struct DriftReport {
    int closed_loop_bound = 0;  // ⌊Q/2⌋, what the closed loop guarantees at the same step
    int frames_above_bound = 0;
    std::vector<DriftSegment> segments;
};

struct AloneComparison {
    std::string method;  // what coding every frame alone means for this codec
    std::uint64_t bytes = 0;
};

struct FramesRecord {
    std::string codec, extension, description;
    bool sequence = false;
    std::optional<Error> error;  // set: the row failed
    std::string failed_stage;    // "encode", "decode", "compare", "alone" (or the caller's "write")
    std::vector<std::vector<std::uint8_t>> coded;  // sequence: the container; else per frame
    std::uint64_t bytes = 0;
    double bits_per_pixel = 0;
    double psnr_db = 0, psnr_min_db = 0, psnr_max_db = 0;
    double max_abs_error_mean = 0, max_abs_error_max = 0;
    double encode_s = 0, decode_s = 0;
    std::vector<FrameResult> frames;
    std::optional<AloneComparison> alone;  // sequence codecs
    std::optional<BoundCheck> bound;       // lossless and closed loop
    std::optional<DriftReport> drift;      // open loop

    bool ok() const { return !error.has_value(); }
};

// The bound a mode guarantees: 0 lossless, ⌊Q/2⌋ closed loop, none for the open loop.
std::optional<int> guaranteed_bound(const codec::SequenceOptions& options);

// `frames`: uint8 RGB(A) of one size; `first` is the scene frame number of frames[0]. Failures
// are returned in the record, never thrown.
FramesRecord run_sequence_codec(const std::vector<Image>& frames, int first, const CodecSpec& spec);
FramesRecord run_per_frame_codec(const std::vector<Image>& frames, int first,
                                 const CodecRunner& runner);

// The analyses of the measured per-frame errors (used by run_sequence_codec).
BoundCheck check_bound(const std::vector<FrameResult>& frames, int bound, std::string derivation);
DriftReport analyse_drift(const std::vector<FrameResult>& frames, int step);

}  // namespace imgtool::pipeline
