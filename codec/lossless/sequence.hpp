// Frame sequences: difference coding over time, as the course describes it — each frame stored as
// its difference to the previous one, with a full keyframe every N frames so that errors cannot
// pile up forever and any frame can be reached by decoding from the keyframe before it.
//
// Modes (uint8 frames of equal shape):
//  - lossless: delta = (frame − previous) mod 256, zigzag bytes; bit-exact.
//  - open-loop lossy: the delta to the ORIGINAL previous frame is quantized with step Q
//    (q = round(d / Q), half away from zero); the decoder adds q·Q to ITS reconstruction, so the
//    quantization errors of successive frames add up (drift) until the next keyframe.
//  - closed-loop lossy: the encoder predicts from the decoder's reconstruction (it runs the
//    decoder itself), so every frame's error is bounded by Q/2, whatever the frame count.
// Keyframes are coded losslessly with the image `lossless` preset in every mode. In lossless mode
// a frame that codes smaller on its own than as a difference becomes an extra keyframe.
// With SequenceCoder::context, keyframes use the `lossless-ctx` preset, and a lossless delta
// frame is the context coder (codec/lossless/context_coder.hpp) in its temporal mode: each
// sample predicted by mixing the spatial MED with the previous frame's sample plus MED of the
// differences to it, weighted by how well each did at the neighbours. Per frame, spatial
// (keyframe) or temporal coding is chosen by their sizes on a band of an eighth of the rows
// (both coded whole for frames under 64 rows), and only the winner is coded whole.
// The file is the .itc container with kind 1 (codec/lossless/FORMAT.md, "Frame sequences").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/lossless/chain.hpp"
#include "color/core/color_space.hpp"

namespace imgtool::codec {

enum class TemporalMode : std::uint8_t { lossless = 0, open_loop = 1, closed_loop = 2 };

std::string_view to_string(TemporalMode m);

// How frames are coded: `fast` — keyframes by the `lossless` preset, deltas by Huffman (or
// RLE + Huffman) over residual bytes; `context` — the context coder for both (see above; lossy
// modes keep their byte-stage deltas).
enum class SequenceCoder : std::uint8_t { fast = 0, context = 1 };

struct SequenceOptions {
    int keyframe_interval = 8;  // a keyframe at frames 0, N, 2N, ... (1 = every frame)
    TemporalMode mode = TemporalMode::lossless;
    int step = 4;  // quantizer step Q for the lossy modes, 1..255
    SequenceCoder coder = SequenceCoder::fast;
};

struct FrameEntry {
    bool keyframe = false;
    std::uint64_t offset = 0, bytes = 0;
};

struct SequenceInfo {
    ImageShape shape;
    ColorSpace color_space = ColorSpace::unknown;
    SequenceOptions options;
    std::vector<FrameEntry> frames;
};

inline constexpr std::uint32_t kMaxSequenceFrames = 65535;

// Encodes the frames (all uint8 with the same width, height and channels).
Result<std::vector<std::uint8_t>> encode_sequence(std::span<const ConstImageView> frames,
                                                  const SequenceOptions& options);

// True when the bytes are a sequence container (magic and kind 1).
bool is_sequence(std::span<const std::uint8_t> bytes);

// Parses and validates the header, frame table and CRC.
Result<SequenceInfo> read_sequence_info(std::span<const std::uint8_t> bytes,
                                        const ImageLimits& limits = {});

// Decodes frame `index`, starting from the keyframe at or before it (random access).
Result<Image> decode_sequence_frame(std::span<const std::uint8_t> bytes, const SequenceInfo& info,
                                    int index, const ImageLimits& limits = {});

// Decodes every frame in order (each frame decoded once).
Result<std::vector<Image>> decode_sequence(std::span<const std::uint8_t> bytes,
                                           const ImageLimits& limits = {});

}  // namespace imgtool::codec
