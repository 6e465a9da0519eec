// Temporal difference coding of frame sequences with keyframes; open- and closed-loop lossy
// modes (see sequence.hpp). File layout: codec/lossless/FORMAT.md, "Frame sequences".
#include "codec/lossless/sequence.hpp"

#include <algorithm>
#include <cstring>

#include "codec/lossless/container.hpp"
#include "codec/lossless/context_coder.hpp"
#include "codec/entropy/checksum.hpp"

namespace imgtool::codec {

namespace {

constexpr std::size_t kFrameTableAt = 36;
constexpr std::size_t kFrameEntryBytes = 17;

// Byte stages tried for temporal residuals; the smaller result is kept.
const Chain kDeltaChains[] = {Chain{{Stage::huffman}, false},
                              Chain{{Stage::rle, Stage::huffman}, false}};

std::uint8_t zigzag8(int d) {  // d mod 256 as a signed byte, zigzagged
    const auto r = std::uint8_t(d);
    return std::uint8_t((r << 1) ^ (r & 0x80 ? 0xFF : 0x00));
}
int unzigzag8(std::uint8_t z) { return (z >> 1) ^ -(z & 1); }

// Round half away from zero: q = sign(d)·floor((|d| + Q/2) / Q), Q/2 rounded down.
int quantize(int d, int step) {
    const int m = (std::abs(d) + step / 2) / step;
    return d < 0 ? -m : m;
}
std::uint16_t zigzag16(int q) { return std::uint16_t(q >= 0 ? 2 * q : -2 * q - 1); }
int unzigzag16(std::uint16_t z) { return (z & 1) ? -int((z + 1) >> 1) : int(z >> 1); }

std::size_t frame_samples(const ImageShape& s) {
    return std::size_t(s.width) * s.height * std::size_t(s.channels);
}

// Packed copy of a view's samples.
std::vector<std::uint8_t> samples_of(ConstImageView v) {
    std::vector<std::uint8_t> out(v.row_bytes() * v.height());
    for (int y = 0; y < v.height(); ++y) std::memcpy(&out[y * v.row_bytes()], v.row(y), v.row_bytes());
    return out;
}

ChainEncoding smallest_delta_encoding(const std::vector<std::uint8_t>& residuals) {
    std::optional<ChainEncoding> best;
    for (const Chain& c : kDeltaChains) {
        auto enc = encode_byte_stream(residuals, c);
        if (enc && (!best || enc->payload.size() < best->payload.size())) best = std::move(*enc);
    }
    return std::move(*best);
}

// A packed uint8 view of samples in the sequence's shape.
ConstImageView view_of(const std::vector<std::uint8_t>& samples, const ImageShape& shape) {
    return ConstImageView(reinterpret_cast<const std::byte*>(samples.data()), shape.width, shape.height,
                          shape.channels, SampleType::uint8, std::ptrdiff_t(shape.width) * shape.channels, ColorSpace::unknown);
}

// Applies a decoded residual stream to `reference` in place, as the decoder does.
Status apply_delta(std::vector<std::uint8_t>& reference, std::span<const std::uint8_t> stream,
                   const SequenceOptions& o) {
    const std::size_t n = reference.size();
    if (o.mode == TemporalMode::lossless) {
        for (std::size_t i = 0; i < n; ++i) {
            reference[i] = std::uint8_t(reference[i] + unzigzag8(stream[i]));
        }
        return {};
    }
    // Lossy: low-byte plane, then high-byte plane of zigzag(q).
    for (std::size_t i = 0; i < n; ++i) {
        const int q = unzigzag16(std::uint16_t(stream[i] | (stream[n + i] << 8)));
        const int v = int(reference[i]) + q * o.step;
        reference[i] = std::uint8_t(std::clamp(v, 0, 255));
    }
    return {};
}

}  // namespace

std::string_view to_string(TemporalMode m) {
    switch (m) {
        case TemporalMode::lossless: return "lossless";
        case TemporalMode::open_loop: return "open-loop";
        case TemporalMode::closed_loop: return "closed-loop";
    }
    return "?";
}

bool is_sequence(std::span<const std::uint8_t> bytes) {
    return is_container(bytes) && bytes.size() > 10 && bytes[10] == 1;
}

Result<std::vector<std::uint8_t>> encode_sequence(std::span<const ConstImageView> frames,
                                                  const SequenceOptions& o) {
    if (frames.empty()) return make_error(ErrorKind::invalid_argument, "no frames to encode");
    if (frames.size() > kMaxSequenceFrames) {
        return make_error(ErrorKind::invalid_argument, "at most 65535 frames");
    }
    if (o.keyframe_interval < 1 || o.keyframe_interval > 65535) {
        return make_error(ErrorKind::invalid_argument, "keyframe interval must be 1..65535");
    }
    if (o.mode != TemporalMode::lossless && (o.step < 1 || o.step > 255)) {
        return make_error(ErrorKind::invalid_argument, "quantizer step must be 1..255");
    }
    const ConstImageView first = frames[0];
    const ImageShape shape{first.width(), first.height(), first.channels(), first.type()};
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const ConstImageView f = frames[i];
        if (f.type() != SampleType::uint8) {
            return make_error(ErrorKind::invalid_argument,
                              "frame " + std::to_string(i) + ": sequences hold uint8 frames");
        }
        if (f.width() != shape.width || f.height() != shape.height ||
            f.channels() != shape.channels) {
            return make_error(ErrorKind::size_mismatch,
                              "frame " + std::to_string(i) + " is " + std::to_string(f.width()) +
                                  "x" + std::to_string(f.height()) + "x" +
                                  std::to_string(f.channels()) + ", frame 0 is " +
                                  std::to_string(shape.width) + "x" +
                                  std::to_string(shape.height) + "x" +
                                  std::to_string(shape.channels));
        }
    }
    const std::size_t n = frame_samples(shape);
    std::vector<std::uint8_t> out;
    write_container_prefix(out, 1, shape, first.color_space(), 0);
    put_le(out, frames.size(), 4);
    put_le(out, std::uint8_t(o.mode), 1);
    put_le(out, 0, 1);
    put_le(out, std::uint16_t(o.mode == TemporalMode::lossless ? 0 : o.step), 2);
    put_le(out, std::uint32_t(o.keyframe_interval), 4);
    const std::size_t table_at = out.size();
    out.resize(out.size() + kFrameEntryBytes * frames.size());

    // `decoded` is what the decoder will hold after each frame; `previous` the original frame.
    std::vector<std::uint8_t> decoded, previous;
    const bool context_lossless = o.coder == SequenceCoder::context && o.mode == TemporalMode::lossless;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const bool scheduled_key = i % std::size_t(o.keyframe_interval) == 0;
        std::vector<std::uint8_t> current = samples_of(frames[i]);
        const std::size_t record_at = out.size();
        std::optional<ChainEncoding> delta;
        std::vector<std::uint8_t> residuals;
        bool skip_intra = false;
        if (!scheduled_key) {
            // Closed loop predicts from the decoder's state, open loop from the original.
            const std::vector<std::uint8_t>& ref =
                o.mode == TemporalMode::open_loop ? previous : decoded;
            if (o.mode == TemporalMode::lossless) {
                residuals.resize(n);
                for (std::size_t k = 0; k < n; ++k) residuals[k] = zigzag8(current[k] - ref[k]);
            } else {
                residuals.resize(2 * n);
                for (std::size_t k = 0; k < n; ++k) {
                    const std::uint16_t z = zigzag16(quantize(int(current[k]) - int(ref[k]), o.step));
                    residuals[k] = std::uint8_t(z);
                    residuals[n + k] = std::uint8_t(z >> 8);
                }
            }
            if (context_lossless) {
                // Spatial or temporal by their cost on a band of rows from the middle of the
                // frame (an eighth of it); only the winner is coded whole. Frames of fewer
                // than 64 rows are coded both ways.
                bool temporal = true, both = shape.height < 64;
                if (!both) {
                    const int rows = shape.height / 8, y0 = shape.height / 2 - rows / 2;
                    const ConstImageView band = *frames[i].region(0, y0, shape.width, rows);
                    const ConstImageView ref_band = *view_of(ref, shape).region(0, y0, shape.width, rows);
                    auto t = ctx_encode(band, CtxOptions{}, ref_band);
                    auto sp = ctx_encode(band, CtxOptions{});
                    if (!t) return t.error();
                    if (!sp) return sp.error();
                    temporal = t->size() < sp->size();
                }
                if (temporal || both) {
                    auto coded = ctx_encode(frames[i], CtxOptions{}, view_of(ref, shape));
                    if (!coded) return coded.error();
                    ChainEncoding enc;
                    enc.chain = Chain{{Stage::ctx}, false};
                    enc.stage_input_bytes.push_back(n);
                    enc.payload = std::move(*coded);
                    delta = std::move(enc);
                }
                skip_intra = temporal && !both;
            } else {
                delta = smallest_delta_encoding(residuals);
            }
        }
        // Lossless mode also tries the frame on its own (spatial coding) and keeps it as an
        // extra keyframe when that is smaller (fast motion, scene cuts). The lossy modes keep
        // the schedule, so their drift and bound stay visible.
        std::optional<ChainEncoding> intra;
        if ((scheduled_key || o.mode == TemporalMode::lossless) && !skip_intra) {
            auto enc = o.coder == SequenceCoder::context ? encode_named(frames[i], "lossless-ctx")
                                                         : encode_lossless(frames[i]);
            if (!enc) return enc.error();
            if (scheduled_key || !delta || enc->payload.size() < delta->payload.size()) intra = std::move(*enc);
        }
        const bool key = intra.has_value();
        if (key) {
            put_le(out, rct_flag(*intra, shape.channels), 1);
            write_stage_record(out, *intra);
            decoded = current;
        } else {
            put_le(out, 0, 1);
            write_stage_record(out, *delta);
            if (Status st = apply_delta(decoded, residuals, o); !st) return st.error();
        }
        previous = std::move(current);
        // Frame table entry: type, offset, length.
        std::vector<std::uint8_t> entry;
        put_le(entry, key ? 0 : 1, 1);
        put_le(entry, record_at, 8);
        put_le(entry, out.size() - record_at, 8);
        std::memcpy(&out[table_at + kFrameEntryBytes * i], entry.data(), kFrameEntryBytes);
    }
    put_le(out, crc32(out), 4);
    return out;
}

Result<SequenceInfo> read_sequence_info(std::span<const std::uint8_t> bytes,
                                        const ImageLimits& limits) {
    ByteReader r(bytes);
    auto prefix = read_container_prefix(r, bytes, limits);
    if (!prefix) return prefix.error();
    if (prefix->kind != 1) return container_error(10, "this container holds a single image");
    if (prefix->shape.type != SampleType::uint8) {
        return container_error(21, "sequence frames must be uint8");
    }
    if (Status st = check_container_crc(bytes); !st) return st.error();
    SequenceInfo info;
    info.shape = prefix->shape;
    info.color_space = prefix->color_space;
    const std::uint32_t count = r.u32le();
    const std::uint8_t mode = r.u8();
    r.u8();
    const std::uint16_t step = r.u16le();
    const std::uint32_t interval = r.u32le();
    if (Status st = r.check("itc sequence header"); !st) return st.error();
    if (count < 1 || count > kMaxSequenceFrames) {
        return container_error(24, "invalid frame count " + std::to_string(count));
    }
    if (mode > 2) return container_error(28, "unknown temporal mode " + std::to_string(mode));
    info.options.mode = TemporalMode(mode);
    if (info.options.mode != TemporalMode::lossless && (step < 1 || step > 255)) {
        return container_error(30, "invalid quantizer step " + std::to_string(step));
    }
    info.options.step = info.options.mode == TemporalMode::lossless ? 1 : step;
    if (interval < 1 || interval > 65535) {
        return container_error(32, "invalid keyframe interval " + std::to_string(interval));
    }
    info.options.keyframe_interval = int(interval);
    const std::size_t body_end = bytes.size() - 4;
    const std::size_t records_at = kFrameTableAt + kFrameEntryBytes * std::size_t(count);
    if (records_at > body_end) {
        return container_error(body_end, "truncated: the frame table of " +
                                             std::to_string(count) + " frames does not fit");
    }
    std::uint64_t expected_offset = records_at;
    for (std::uint32_t i = 0; i < count; ++i) {
        const std::size_t at = r.offset();
        FrameEntry e;
        const std::uint8_t type = r.u8();
        e.offset = r.u64le();
        e.bytes = r.u64le();
        if (type > 1) return container_error(at, "unknown frame type " + std::to_string(type));
        e.keyframe = type == 0;
        // Frames 0, N, 2N, ... must be keyframes; the encoder may add more.
        if (i % interval == 0 && !e.keyframe) {
            return container_error(at, "frame " + std::to_string(i) +
                                           " must be a keyframe (interval " +
                                           std::to_string(interval) + ")");
        }
        // Records are contiguous and in order: no overlaps, nothing outside the body.
        if (e.offset != expected_offset || e.bytes > body_end - e.offset || e.bytes == 0) {
            return container_error(at, "frame " + std::to_string(i) + " has an invalid extent");
        }
        expected_offset = e.offset + e.bytes;
        info.frames.push_back(e);
    }
    if (Status st = r.check("itc frame table"); !st) return st.error();
    if (expected_offset != body_end) {
        return container_error(expected_offset, "unexpected bytes after the last frame");
    }
    return info;
}

namespace {

// Decodes frame i's record onto `state` (the previous decoded frame; replaced for keyframes).
Status decode_record(std::span<const std::uint8_t> bytes, const SequenceInfo& info, int i,
                     std::vector<std::uint8_t>& state, const ImageLimits& limits) {
    const FrameEntry& e = info.frames[std::size_t(i)];
    ByteReader r(bytes.first(std::size_t(e.offset + e.bytes)));
    r.skip(std::size_t(e.offset));
    const std::uint8_t flags = r.u8();
    auto rec = read_stage_record(r, std::size_t(e.offset + e.bytes));
    if (!rec) return rec.error();
    if (r.offset() != e.offset + e.bytes) {
        return container_error(r.offset(), "frame " + std::to_string(i) + " has trailing bytes");
    }
    const auto payload = bytes.subspan(std::size_t(rec->payload_offset), std::size_t(rec->payload_bytes));
    const std::size_t n = frame_samples(info.shape);
    if (e.keyframe) {
        if (flags > 1) return container_error(std::size_t(e.offset), "unknown keyframe flags");
        rec->chain.rct = flags & 1;
        auto img = decode_chain(rec->chain, rec->stage_input_bytes, payload, info.shape, limits);
        if (!img) return img.error();
        state.assign(reinterpret_cast<const std::uint8_t*>(img->data()),
                     reinterpret_cast<const std::uint8_t*>(img->data()) + n);
        return {};
    }
    if (flags != 0) return container_error(std::size_t(e.offset), "unknown delta frame flags");
    if (state.size() != n) {
        return container_error(std::size_t(e.offset), "delta frame without a decoded keyframe");
    }
    if (!rec->chain.stages.empty() && rec->chain.stages.front() == Stage::ctx) {
        // A context-coded difference image (lossless mode only).
        if (info.options.mode != TemporalMode::lossless) {
            return container_error(std::size_t(e.offset), "a context-coded delta frame in a lossy sequence");
        }
        if (rec->chain.stages.size() != 1 || rec->stage_input_bytes[0] != n) {
            return container_error(std::size_t(e.offset), "a context-coded delta frame has the ctx stage alone");
        }
        auto img = ctx_decode(payload, info.shape.width, info.shape.height, info.shape.channels, SampleType::uint8,
                              limits, view_of(state, info.shape));
        if (!img) return img.error();
        const auto* p = reinterpret_cast<const std::uint8_t*>(img->data());
        std::copy(p, p + n, state.begin());
        return {};
    }
    const std::size_t stream_bytes = info.options.mode == TemporalMode::lossless ? n : 2 * n;
    auto stream = decode_byte_stream(rec->chain, rec->stage_input_bytes, payload, stream_bytes);
    if (!stream) return stream.error();
    return apply_delta(state, *stream, info.options);
}

Result<Image> to_image(const std::vector<std::uint8_t>& samples, const SequenceInfo& info,
                       const ImageLimits& limits) {
    auto img = Image::create(info.shape.width, info.shape.height, info.shape.channels,
                             SampleType::uint8, info.color_space, limits);
    if (!img) return img;
    std::memcpy(img->data(), samples.data(), samples.size());
    return img;
}

}  // namespace

Result<Image> decode_sequence_frame(std::span<const std::uint8_t> bytes, const SequenceInfo& info,
                                    int index, const ImageLimits& limits) {
    if (index < 0 || std::size_t(index) >= info.frames.size()) {
        return make_error(ErrorKind::invalid_argument,
                          "frame " + std::to_string(index) + " does not exist (the sequence has " +
                              std::to_string(info.frames.size()) + ")");
    }
    int key = index;
    while (!info.frames[std::size_t(key)].keyframe) --key;  // frame 0 is always a keyframe
    std::vector<std::uint8_t> state;
    for (int i = key; i <= index; ++i) {
        if (Status st = decode_record(bytes, info, i, state, limits); !st) return st.error();
    }
    return to_image(state, info, limits);
}

Result<std::vector<Image>> decode_sequence(std::span<const std::uint8_t> bytes,
                                           const ImageLimits& limits) {
    auto info = read_sequence_info(bytes, limits);
    if (!info) return info.error();
    std::vector<Image> frames;
    std::vector<std::uint8_t> state;
    for (std::size_t i = 0; i < info->frames.size(); ++i) {
        if (Status st = decode_record(bytes, *info, int(i), state, limits); !st) return st.error();
        auto img = to_image(state, *info, limits);
        if (!img) return img.error();
        frames.push_back(std::move(*img));
    }
    return frames;
}

}  // namespace imgtool::codec
