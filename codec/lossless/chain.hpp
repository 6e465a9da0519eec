// Codec chains: the course's lossless methods as composable stages joined with '+'
// ("diff+rle+huffman", "diff+huffman", "deflate", ...), and the `lossless` preset that picks the
// smallest chain for an image.
//
// A chain starts from the image: `diff` (difference coding, codec/lossless/predict.hpp) as first stage
// turns it into planar residual bytes; without it the stages see the raw interleaved samples
// (rows top to bottom, uint16/float little-endian). Every further stage maps a byte stream to a
// byte stream: `rle` (escape-symbol RLE), `rle-packbits` (PackBits), `huffman` (canonical
// Huffman), `huffman4` (the same with four interleaved streams per block and 12-bit codes, for
// fast decoding), `deflate` (zlib, the reference). An RLE stage applied directly to raw samples runs
// on whole pixels; anywhere else on bytes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "color/core/image.hpp"

namespace imgtool::codec {

// Stage ids as stored in the container (codec/lossless/FORMAT.md); never renumber.
enum class Stage : std::uint8_t {
    rle = 1,
    rle_packbits = 2,
    diff = 3,
    huffman = 4,
    deflate = 5,
    ctx = 6,       // context-modelled coding of the image (codec/lossless/context_coder.hpp)
    huffman4 = 7,  // four-stream 12-bit Huffman (codec/entropy/huffman4.hpp)
};

// Image stages (they read the image, not a byte stream): diff and ctx, first in a chain only.
constexpr bool is_image_stage(Stage s) { return s == Stage::diff || s == Stage::ctx; }

inline constexpr std::size_t kMaxChainStages = 8;

std::string_view to_string(Stage s);

struct Chain {
    std::vector<Stage> stages;
    bool rct = true;  // diff: decorrelate R, G, B first (G, R−G, B−G)

    std::string to_string() const;  // "diff+rle+huffman"
    bool operator==(const Chain&) const = default;
};

// Parses "stage+stage+..."; an image stage (diff, ctx) only first, at most kMaxChainStages stages.
Result<Chain> parse_chain(std::string_view text);

// The outcome of encoding: the chain used, the size of the stream each stage consumed (what its
// decoder must give back), and the final bytes.
struct ChainEncoding {
    Chain chain;
    std::vector<std::uint64_t> stage_input_bytes;
    std::vector<std::uint8_t> payload;
};

// Whether the chain can code images of this type (diff and ctx need integer samples).
Status check_chain(const Chain& chain, SampleType type);

Result<ChainEncoding> encode_chain(ConstImageView image, const Chain& chain);

// The `lossless` preset, made for speed (README, "The fast lossless preset"): the predictor of
// each row chosen from a sample of the row (DiffOptions::sampled_choice), then diff+huffman4
// with blocks of at most 64 KiB inside each residual plane; diff+huffman as well for residuals
// below 256 KiB, diff+rle+huffman4 / diff+deflate (zlib level 2) where the residuals suggest
// they can win (see chain.cpp); the smallest payload is kept. Deterministic. Float: deflate.
Result<ChainEncoding> encode_lossless(ConstImageView image);

// The named presets, each a way of choosing and running a chain:
//  - "lossless": encode_lossless above (difference coding, Huffman, chosen candidates; fast);
//  - "lossless-ctx": the `ctx` stage (codec/lossless/context_coder.hpp) with its rANS coder;
//  - "lossless-ctx-golomb": the same model with T.87's Golomb–Rice codes (JPEG-LS-like).
// Every preset's output decodes through decode_chain like any chain.
std::span<const std::string_view> lossless_presets();
bool is_lossless_preset(std::string_view name);
// A preset by name, or else a chain ("diff+huffman"): parse_chain's and encode_chain's errors.
Result<ChainEncoding> encode_named(ConstImageView image, std::string_view preset_or_chain);

// Byte stages alone on a byte stream (elements of one byte): the chain must not contain diff.
// Used for streams that are not images, such as temporal residuals of frame sequences.
Result<ChainEncoding> encode_byte_stream(std::vector<std::uint8_t> stream, const Chain& chain);
// Inverts encode_byte_stream; the result must have exactly expected_bytes (stated sizes are
// bounded by 2·expected_bytes + 65536 before any allocation).
Result<std::vector<std::uint8_t>> decode_byte_stream(const Chain& chain,
                                                     std::span<const std::uint64_t> stage_input_bytes,
                                                     std::span<const std::uint8_t> payload,
                                                     std::size_t expected_bytes);

struct ImageShape {
    int width = 0, height = 0, channels = 0;
    SampleType type = SampleType::uint8;
};

// Inverts encode_chain. Every stated size is checked against the image's raw size before any
// allocation (no stage legitimately expands data by more than 2× plus a small constant).
Result<Image> decode_chain(const Chain& chain, std::span<const std::uint64_t> stage_input_bytes,
                           std::span<const std::uint8_t> payload, const ImageShape& shape,
                           const ImageLimits& limits = {});

}  // namespace imgtool::codec
