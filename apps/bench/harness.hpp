// The benchmark machinery every `imgtool bench AREA` uses: warm-up runs, then the median of
// at least five timed runs of the operation alone (setup stays outside the timed function),
// measured in-process with a monotonic clock; results as a table, JSON Lines or CSV, with a
// reference library's figure and the ratio when one ran in the same process; and the block
// every codec-like bench runs (measure_codec: code, decode, compare, time).
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::bench {

struct TimingOptions {
    int warmup_runs = 3;
    int runs = 5;            // at least 5 are always made
    double min_seconds = 0;  // keep running (beyond `runs`) until this much time was measured
};

struct Timing {
    double median_s = 0, min_s = 0, max_s = 0;
    int runs = 0;
};

// Times `op` (which must do the operation alone, nothing else); a `false` return aborts.
Timing time_operation(const std::function<void()>& op, const TimingOptions& options = {});
// Times several operations in alternation (a run of each, in turn, per round), so that a
// transient slowdown of the machine (another process, a frequency change) falls on all of them
// alike and their ratio stays steady between invocations; every operation gets at least the
// runs and the min_seconds of `options`. One Timing per operation, in order.
std::vector<Timing> time_interleaved(std::span<const std::function<void()>> ops,
                                     const TimingOptions& options = {});

// Median of a non-empty list of seconds.
double median(std::vector<double> values);

struct Measurement {
    std::string name;   // what ran, e.g. "imgtool" or "libpng"
    std::string unit;   // of `value`, e.g. "MP/s"
    double value = 0;   // higher is better for throughputs
    Timing timing;
};

// One result: a case (input), an operation and variant, the project's figure and optionally a
// reference library's figure with ratio = ours / reference.
struct Record {
    std::string area;       // "io", "codec", ...
    std::string input;      // file or case name
    std::string operation;  // "read", "write", ...
    std::string variant;    // format, codec, method ...
    Measurement measured;
    std::optional<Measurement> reference;
    nlohmann::json extra = nlohmann::json::object();  // area-specific figures (bytes, PSNR, ...)

    std::optional<double> ratio() const;
    nlohmann::json to_json() const;
};

class Report {
public:
    void add(Record record) { records_.push_back(std::move(record)); }
    const std::vector<Record>& records() const { return records_; }

    // Aligned table on stdout.
    void print_table() const;
    // One JSON object per line on stdout.
    void print_json_lines() const;
    // CSV with a header row, written atomically.
    Status write_csv(const std::string& path) const;

private:
    std::vector<Record> records_;
};

// Throughput: `megapixels` over the median time of `t`, in MP/s.
Measurement megapixels_per_second(const std::string& name, double megapixels, const Timing& t);

// ---- Codec measurements ------------------------------------------------------------------------
// The block of the codec-like benches (lossless chains, JPEG, quantizers, frame sequences and
// their reference libraries): encode once, decode once, compare the decoded frames with the
// input (outside the timed runs), then time encode alone and, optionally, decode alone.
//
// A coder under test keeps its coded form between the two calls: encode() codes the frames and
// keeps what it produced (bytes, or a quantizer's palette and indices), returning its size in
// bytes (0 when it is no byte string); decode() rebuilds the frames from what encode() kept.
// Both are the timed operations, so they do the operation alone.
using Bytes = std::vector<std::uint8_t>;

struct CoderPair {
    std::function<Result<std::size_t>(std::span<const ConstImageView> frames)> encode;
    // One view per input frame, valid until the next call of either function.
    std::function<Result<std::vector<ConstImageView>>()> decode;
    // The bytes encode() kept (byte coders); empty for other coders.
    std::function<std::span<const std::uint8_t>()> coded;
};

// Decoding of a byte coder: the pixels of `bytes`, as a view of storage the function keeps
// (valid until its next call).
using DecodeFn = std::function<Result<ConstImageView>(const Bytes& bytes)>;

// The common case: one still image to bytes and back.
CoderPair byte_coder(std::function<Result<Bytes>(ConstImageView)> encode, DecodeFn decode);
// A DecodeFn of a decoder that returns an Image (the last one is kept).
DecodeFn keep_image(std::function<Result<Image>(const Bytes&)> decode);
// A DecodeFn of a decoder that fills a byte buffer (resized as needed, reused across calls, as
// the reference libraries are called) with pixels laid out as `like`: its width, height,
// channels, sample type and colour space, packed rows. `failure` is the error message.
DecodeFn into_buffer(std::function<bool(const Bytes& bytes, Bytes& pixels)> decode, ConstImageView like,
                     std::string failure);
// `pixels` viewed with the layout of `like` (packed rows).
ConstImageView packed_like(const Bytes& pixels, ConstImageView like);

struct CodecMeasureOptions {
    TimingOptions timing;
    bool time_decode = true;  // false: decode() runs once, for the comparison only
    bool ssim = false;        // also SSIM (color/core/metrics.hpp, on luma) per frame
    // Called once per frame with the input and the decoded frame, before the timed runs, for
    // the caller's own figures (luma PSNR, ΔE00); an error aborts the measurement.
    std::function<Status(std::size_t frame, ConstImageView input, ConstImageView decoded)> inspect;
    bool time_encode = true;  // false: encode() runs once (measure_codec_pair times both)
};

// The comparison of one decoded frame with its input (color/core/metrics.hpp error_stats).
struct FrameFigures {
    double psnr_db = 0, max_abs_error = 0, mse = 0;
    std::optional<double> ssim;
};

struct CodecMeasurement {
    std::size_t bytes = 0;      // what encode() returned
    double bits_per_pixel = 0;  // 8 · bytes / pixels of all frames
    double psnr_db = 0;         // one frame: its PSNR; several: from the frames' mean MSE
    double max_abs_error = 0;   // the largest over all frames
    std::optional<double> ssim; // the frames' mean (when asked for)
    bool exact = false;         // every decoded sample equals the input's (same_pixels)
    std::vector<FrameFigures> frames;
    Bytes coded;                // the coded bytes of a byte coder (a copy), else empty
    Timing encode;
    std::optional<Timing> decode;  // when timed
};

Result<CodecMeasurement> measure_codec(std::span<const ConstImageView> frames, const CoderPair& coder,
                                       const CodecMeasureOptions& options);
Result<CodecMeasurement> measure_codec(ConstImageView input, const CoderPair& coder,
                                       const CodecMeasureOptions& options);
// Two coders of the same input (ours and a reference library's): each compared as by
// measure_codec, then their encodes timed in alternation and their decodes likewise
// (time_interleaved), so that the ratio of the two is what one run of the bench can trust.
// `b_options` decides b's inspection and whether its decode is timed; timing comes from `a_options`.
Result<std::pair<CodecMeasurement, CodecMeasurement>> measure_codec_pair(
    ConstImageView input, const CoderPair& a, const CodecMeasureOptions& a_options, const CoderPair& b,
    const CodecMeasureOptions& b_options);

}  // namespace imgtool::bench
