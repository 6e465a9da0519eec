// Encoding and decoding through a chain of stages, and the `lossless` preset.
#include "codec/lossless/chain.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

#include "codec/lossless/context_coder.hpp"
#include "codec/lossless/deflate.hpp"
#include "codec/entropy/huffman.hpp"
#include "codec/entropy/huffman4.hpp"
#include "codec/lossless/predict.hpp"
#include "codec/lossless/rle.hpp"

namespace imgtool::codec {

static_assert(std::endian::native == std::endian::little,
              "raw samples are stored little-endian; add byte swapping for big-endian hosts");

std::string_view to_string(Stage s) {
    switch (s) {
        case Stage::rle: return "rle";
        case Stage::rle_packbits: return "rle-packbits";
        case Stage::diff: return "diff";
        case Stage::huffman: return "huffman";
        case Stage::deflate: return "deflate";
        case Stage::ctx: return "ctx";
        case Stage::huffman4: return "huffman4";
    }
    return "?";
}

std::string Chain::to_string() const {
    std::string s;
    for (Stage st : stages) {
        if (!s.empty()) s += '+';
        s += codec::to_string(st);
    }
    return s;
}

Result<Chain> parse_chain(std::string_view text) {
    Chain chain;
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t end = text.find('+', start);
        if (end == std::string_view::npos) end = text.size();
        std::string_view name = text.substr(start, end - start);
        bool found = false;
        for (Stage s : {Stage::rle, Stage::rle_packbits, Stage::diff, Stage::huffman,
                        Stage::deflate, Stage::ctx, Stage::huffman4}) {
            if (name == to_string(s)) {
                chain.stages.push_back(s);
                found = true;
            }
        }
        if (!found) {
            return make_error(ErrorKind::invalid_argument,
                              "unknown codec stage '" + std::string(name) + "' in '" +
                                  std::string(text) +
                                  "' (stages: rle, rle-packbits, diff, ctx, huffman, huffman4, deflate)");
        }
        start = end + 1;
    }
    for (std::size_t i = 1; i < chain.stages.size(); ++i) {
        if (is_image_stage(chain.stages[i])) {
            return make_error(ErrorKind::invalid_argument,
                              "'" + std::string(to_string(chain.stages[i])) +
                                  "' works on the image and must be the first stage");
        }
    }
    if (chain.stages.size() > kMaxChainStages) {
        return make_error(ErrorKind::invalid_argument,
                          "a chain has at most " + std::to_string(kMaxChainStages) + " stages");
    }
    return chain;
}

Status check_chain(const Chain& chain, SampleType type) {
    if (chain.stages.empty() || chain.stages.size() > kMaxChainStages) {
        return make_error(ErrorKind::invalid_argument, "a chain has 1 to 8 stages");
    }
    for (std::size_t i = 0; i < chain.stages.size(); ++i) {
        if (is_image_stage(chain.stages[i]) && i != 0) {
            return make_error(ErrorKind::invalid_argument,
                              "'" + std::string(to_string(chain.stages[i])) + "' must be the first stage");
        }
    }
    if (chain.stages.front() == Stage::diff && type == SampleType::float32) {
        return make_error(ErrorKind::invalid_argument,
                          "difference coding needs uint8 or uint16 samples, not float");
    }
    if (chain.stages.front() == Stage::ctx && type == SampleType::float32) {
        return make_error(ErrorKind::invalid_argument,
                          "context coding needs uint8 or uint16 samples, not float");
    }
    return {};
}

namespace {

std::vector<std::uint8_t> raw_bytes(ConstImageView image) {
    std::vector<std::uint8_t> out(image.row_bytes() * image.height());
    for (int y = 0; y < image.height(); ++y) {
        std::memcpy(out.data() + y * image.row_bytes(), image.row(y), image.row_bytes());
    }
    return out;
}

std::vector<std::uint8_t> encode_stage(Stage s, std::span<const std::uint8_t> in,
                                       std::size_t element_bytes) {
    switch (s) {
        case Stage::rle: return rle_escape_encode(in, element_bytes);
        case Stage::rle_packbits: return packbits_encode(in, element_bytes);
        case Stage::huffman: return huffman_encode_bytes(in);
        case Stage::deflate: return deflate_encode(in, 9);
        case Stage::huffman4: return huffman4_encode_bytes(in);
        case Stage::diff:
        case Stage::ctx: break;
    }
    return {};
}

Result<std::vector<std::uint8_t>> decode_stage(Stage s, std::span<const std::uint8_t> in,
                                               std::size_t element_bytes, std::size_t expected) {
    Result<std::vector<std::uint8_t>> out = std::vector<std::uint8_t>{};
    switch (s) {
        case Stage::rle: out = rle_escape_decode_exact(in, element_bytes, expected); break;
        case Stage::rle_packbits: out = packbits_decode_exact(in, element_bytes, expected); break;
        case Stage::huffman: out = huffman_decode_bytes(in, expected); break;
        case Stage::deflate: out = deflate_decode(in, expected); break;
        case Stage::huffman4: out = huffman4_decode_bytes(in, expected); break;
        case Stage::diff:
        case Stage::ctx:
            return make_error(ErrorKind::corrupt_data,
                              "'" + std::string(to_string(s)) + "' is not a byte stage");
    }
    // Decoding to a size the container states: running past it means the container and the
    // stream disagree, a corrupt file rather than one beyond a limit.
    if (!out && out.error().kind == ErrorKind::limit_exceeded) {
        Error e = out.error();
        e.kind = ErrorKind::corrupt_data;
        e.message += " (the container states " + std::to_string(expected) + " bytes)";
        return e;
    }
    if (out && out->size() != expected) {
        return make_error(ErrorKind::corrupt_data,
                          std::string(to_string(s)) + ": decodes to " +
                              std::to_string(out->size()) + " bytes, the container says " +
                              std::to_string(expected));
    }
    return out;
}

// Elements the first byte stage sees: whole pixels of raw samples (samples when a pixel is
// wider than RLE's 8-byte elements, i.e. float RGB/RGBA), else bytes.
std::size_t element_bytes_for(const Chain& chain, std::size_t index, std::size_t pixel_bytes) {
    if (index != 0 || is_image_stage(chain.stages.front())) return 1;
    return pixel_bytes <= kRleMaxElementBytes ? pixel_bytes : sizeof(float);
}

}  // namespace

namespace {

// Applies chain.stages[first..] to `stream`, recording each stage's input size.
Status apply_byte_stages(const Chain& chain, std::size_t first, std::size_t pixel_bytes,
                         std::vector<std::uint8_t>& stream, std::vector<std::uint64_t>& sizes) {
    for (std::size_t i = first; i < chain.stages.size(); ++i) {
        sizes.push_back(stream.size());
        const bool had_input = !stream.empty();
        stream = encode_stage(chain.stages[i], stream, element_bytes_for(chain, i, pixel_bytes));
        // Every stage's encoding of non-empty input is non-empty; empty means it refused.
        if (had_input && stream.empty()) {
            return make_error(ErrorKind::invalid_argument,
                              std::string(to_string(chain.stages[i])) +
                                  ": cannot code this stream");
        }
    }
    return {};
}

// Fraction of the bytes that lie in all-zero aligned 8-byte words: a cheap measure (n/8 word
// tests) of long zero runs. Short runs cost Huffman about one bit per zero already; only long
// runs leave RLE something to remove, and every run of 15 or more zeros covers such a word.
double zero_word_fraction(std::span<const std::uint8_t> s) {
    std::size_t zero_words = 0;
    const std::size_t words = s.size() / 8;
    for (std::size_t w = 0; w < words; ++w) {
        std::uint64_t word;
        std::memcpy(&word, s.data() + 8 * w, 8);
        zero_words += word == 0;
    }
    return s.empty() ? 0.0 : 8.0 * double(zero_words) / double(s.size());
}

}  // namespace

Result<ChainEncoding> encode_chain(ConstImageView image, const Chain& chain) {
    if (Status st = check_chain(chain, image.type()); !st) return st.error();
    if (image.empty()) return make_error(ErrorKind::invalid_argument, "cannot code an empty image");
    ChainEncoding enc;
    enc.chain = chain;
    std::vector<std::uint8_t> stream;
    std::size_t first_byte_stage = 0;
    if (chain.stages.front() == Stage::diff) {
        enc.stage_input_bytes.push_back(image.row_bytes() * image.height());
        stream = diff_encode(image, DiffOptions{chain.rct, std::nullopt});
        first_byte_stage = 1;
    } else if (chain.stages.front() == Stage::ctx) {
        enc.stage_input_bytes.push_back(image.row_bytes() * image.height());
        auto coded = ctx_encode(image);
        if (!coded) return coded.error();
        stream = std::move(*coded);
        enc.chain.rct = false;  // ctx chooses and records its own colour transform
        first_byte_stage = 1;
    } else {
        stream = raw_bytes(image);
    }
    if (Status st = apply_byte_stages(chain, first_byte_stage, image.pixel_bytes(), stream,
                                      enc.stage_input_bytes);
        !st)
        return st.error();
    enc.payload = std::move(stream);
    return enc;
}

namespace {

// zlib level of the preset's deflate candidate. On a 1920x2400 screenshot (README, "The fast
// lossless preset") the whole preset coded to 0.41 bits/pixel at 10 MP/s with level 9, 0.46 at
// 23 MP/s with level 6 (before the faster residuals), and, with the sampled predictor choice,
// 0.88 at 65 MP/s with level 1, 0.82 at 61 with level 2, 0.65 at 33..62 (noisy) with level 3;
// PNG level 6 wrote 1.18 at 32 MP/s. Level 2 keeps a margin above 30 MP/s.
constexpr int kPresetDeflateLevel = 2;

// Block lengths for huffman4 over diff_encode's layout: the row predictor ids go with the first
// block, and every residual plane (W·H bytes) is cut into equal blocks of at most
// kPresetBlockBytes, so that a code never mixes two planes and follows the statistics down the
// image. On the Kodak photographs, one block per plane gave 10.585 bits/pixel, halves 10.522,
// 64 KiB blocks 10.43 (smaller blocks save less and cost the decoder a table build each).
constexpr std::size_t kPresetBlockBytes = std::size_t{64} << 10;

std::vector<std::size_t> plane_blocks(ConstImageView image) {
    const std::size_t plane = std::size_t(image.width()) * std::size_t(image.height());
    const std::size_t planes = std::size_t(image.channels()) * sample_bytes(image.type());
    const std::size_t pieces = (plane + kPresetBlockBytes - 1) / kPresetBlockBytes;
    std::vector<std::size_t> blocks;
    for (std::size_t k = 0; k < planes; ++k) {
        for (std::size_t i = 0; i < pieces; ++i) {
            std::size_t b = plane * (i + 1) / pieces - plane * i / pieces;
            if (k == 0 && i == 0) b += std::size_t(image.height());
            blocks.push_back(b);
        }
    }
    return blocks;
}

}  // namespace

Result<ChainEncoding> encode_lossless(ConstImageView image) {
    if (image.empty()) return make_error(ErrorKind::invalid_argument, "cannot code an empty image");
    if (image.type() == SampleType::float32) {
        return encode_chain(image, Chain{{Stage::deflate}, true});
    }
    // The residuals are computed once and shared by every candidate; a candidate is tried only
    // when the residuals suggest it can win, so photographs cost one Huffman pass:
    //  - diff+huffman4 always, its blocks aligned with the residual planes (fast to decode);
    //  - diff+huffman as well when the residuals are small (< 256 KiB), where huffman4's
    //    per-plane headers and stream sizes weigh;
    //  - diff+rle+huffman4 when at least 20 % of the residual bytes are in all-zero aligned
    //    8-byte words, i.e. long zero runs (flat areas, renderings, screenshots), which a
    //    per-byte Huffman code cannot shrink below 1 bit per byte;
    //  - diff+deflate, at zlib level kPresetDeflateLevel (the decoder does not care which),
    //    when the best so far is below 2 bits per residual byte (synthetic content, where
    //    LZ77 matches of repeated patterns pay off).
    const std::vector<std::uint8_t> residuals =
        diff_encode(image, DiffOptions{true, std::nullopt, /*sampled_choice=*/true});
    const std::uint64_t raw = image.row_bytes() * image.height();
    std::optional<ChainEncoding> best;
    auto keep = [&](std::vector<Stage> stages, std::vector<std::uint64_t> sizes,
                    std::vector<std::uint8_t> payload) {
        if (best && payload.size() >= best->payload.size()) return;
        ChainEncoding enc;
        enc.chain = Chain{std::move(stages), true};
        enc.stage_input_bytes = std::move(sizes);
        enc.payload = std::move(payload);
        best = std::move(enc);
    };
    const std::vector<std::size_t> blocks = plane_blocks(image);
    keep({Stage::diff, Stage::huffman4}, {raw, residuals.size()},
         huffman4_encode_bytes(residuals, blocks));
    if (residuals.size() < (std::size_t{256} << 10)) {
        keep({Stage::diff, Stage::huffman}, {raw, residuals.size()},
             huffman_encode_bytes(residuals));
    }
    if (zero_word_fraction(residuals) >= 0.20) {
        std::vector<std::uint8_t> runs = rle_escape_encode(residuals, 1);
        const std::uint64_t runs_bytes = runs.size();
        keep({Stage::diff, Stage::rle, Stage::huffman4}, {raw, residuals.size(), runs_bytes},
             huffman4_encode_bytes(runs));
    }
    if (8.0 * double(best->payload.size()) < 2.0 * double(residuals.size())) {
        keep({Stage::diff, Stage::deflate}, {raw, residuals.size()},
             deflate_encode(residuals, kPresetDeflateLevel));
    }
    return std::move(*best);
}

namespace {

constexpr std::string_view kPresets[] = {"lossless", "lossless-ctx", "lossless-ctx-golomb"};

}  // namespace

std::span<const std::string_view> lossless_presets() { return kPresets; }

bool is_lossless_preset(std::string_view name) {
    return std::find(std::begin(kPresets), std::end(kPresets), name) != std::end(kPresets);
}

Result<ChainEncoding> encode_named(ConstImageView image, std::string_view name) {
    if (name == "lossless") return encode_lossless(image);
    if (name == "lossless-ctx" || name == "lossless-ctx-golomb") {
        if (image.empty()) return make_error(ErrorKind::invalid_argument, "cannot code an empty image");
        CtxOptions o;
        o.entropy = name == "lossless-ctx" ? CtxEntropy::ans : CtxEntropy::golomb;
        auto coded = ctx_encode(image, o);
        if (!coded) return coded.error();
        ChainEncoding enc;
        enc.chain = Chain{{Stage::ctx}, false};
        enc.stage_input_bytes.push_back(image.row_bytes() * image.height());
        enc.payload = std::move(*coded);
        return enc;
    }
    auto chain = parse_chain(name);
    if (!chain) return chain.error();
    return encode_chain(image, *chain);
}

Result<ChainEncoding> encode_byte_stream(std::vector<std::uint8_t> stream, const Chain& chain) {
    for (Stage s : chain.stages) {
        if (is_image_stage(s)) {
            return make_error(ErrorKind::invalid_argument, "a byte stream chain has no image stage (diff, ctx)");
        }
    }
    if (chain.stages.empty() || chain.stages.size() > kMaxChainStages) {
        return make_error(ErrorKind::invalid_argument, "a chain has 1 to 8 stages");
    }
    ChainEncoding enc;
    enc.chain = chain;
    if (Status st = apply_byte_stages(chain, 0, 1, stream, enc.stage_input_bytes); !st) {
        return st.error();
    }
    enc.payload = std::move(stream);
    return enc;
}

Result<std::vector<std::uint8_t>> decode_byte_stream(const Chain& chain,
                                                     std::span<const std::uint64_t> stage_input_bytes,
                                                     std::span<const std::uint8_t> payload,
                                                     std::size_t expected_bytes) {
    if (chain.stages.empty() || chain.stages.size() > kMaxChainStages ||
        stage_input_bytes.size() != chain.stages.size()) {
        return make_error(ErrorKind::corrupt_data, "invalid stage table");
    }
    if (stage_input_bytes[0] != expected_bytes) {
        return make_error(ErrorKind::corrupt_data, "stream size disagrees with the frame size");
    }
    const std::uint64_t bound = 2 * std::uint64_t(expected_bytes) + 65536;
    for (std::uint64_t n : stage_input_bytes) {
        if (n > bound) {
            return make_error(ErrorKind::limit_exceeded,
                              "stage size " + std::to_string(n) + " exceeds the bound " +
                                  std::to_string(bound));
        }
    }
    std::vector<std::uint8_t> stream(payload.begin(), payload.end());
    for (std::size_t i = chain.stages.size(); i-- > 0;) {
        if (is_image_stage(chain.stages[i])) {
            return make_error(ErrorKind::corrupt_data, "a byte stream chain has no image stage (diff, ctx)");
        }
        auto out = decode_stage(chain.stages[i], stream, 1, std::size_t(stage_input_bytes[i]));
        if (!out) return out.error();
        stream = std::move(*out);
    }
    return stream;
}

Result<Image> decode_chain(const Chain& chain, std::span<const std::uint64_t> stage_input_bytes,
                           std::span<const std::uint8_t> payload, const ImageShape& shape,
                           const ImageLimits& limits) {
    if (Status st = check_chain(chain, shape.type); !st) {
        Error e = st.error();
        e.kind = ErrorKind::corrupt_data;
        return e;
    }
    auto raw = checked_image_bytes(std::uint64_t(std::max(shape.width, 0)),
                                   std::uint64_t(std::max(shape.height, 0)), shape.channels,
                                   shape.type, limits);
    if (!raw) return raw.error();
    if (shape.width <= 0 || shape.height <= 0) {
        return make_error(ErrorKind::corrupt_data, "empty image dimensions");
    }
    if (stage_input_bytes.size() != chain.stages.size()) {
        return make_error(ErrorKind::corrupt_data, "stage size table does not match the chain");
    }
    const bool diff = chain.stages.front() == Stage::diff;
    const bool image_stage = is_image_stage(chain.stages.front());
    if (image_stage && stage_input_bytes[0] != *raw) {
        return make_error(ErrorKind::corrupt_data,
                          std::string(to_string(chain.stages.front())) + " stage size disagrees with the image size");
    }
    // Bound every stated size before allocating: no stage expands by more than 2x + 64 KiB.
    const std::uint64_t bound = 2 * std::uint64_t(*raw) + 65536 + std::uint64_t(shape.height);
    for (std::uint64_t n : stage_input_bytes) {
        if (n > bound) {
            return make_error(ErrorKind::limit_exceeded,
                              "stage size " + std::to_string(n) + " exceeds the bound " +
                                  std::to_string(bound) + " for this image");
        }
    }
    std::vector<std::uint8_t> stream(payload.begin(), payload.end());
    const std::size_t pixel_bytes = std::size_t(shape.channels) * sample_bytes(shape.type);
    const std::size_t first_byte_stage = image_stage ? 1 : 0;
    for (std::size_t i = chain.stages.size(); i-- > first_byte_stage;) {
        auto out = decode_stage(chain.stages[i], stream, element_bytes_for(chain, i, pixel_bytes),
                                std::size_t(stage_input_bytes[i]));
        if (!out) return out.error();
        stream = std::move(*out);
    }
    if (diff) {
        return diff_decode(stream, shape.width, shape.height, shape.channels, shape.type,
                           DiffOptions{chain.rct, std::nullopt}, limits);
    }
    if (image_stage) return ctx_decode(stream, shape.width, shape.height, shape.channels, shape.type, limits);
    if (stream.size() != *raw) {
        return make_error(ErrorKind::corrupt_data,
                          "decoded " + std::to_string(stream.size()) + " bytes, the image needs " +
                              std::to_string(*raw));
    }
    auto img = Image::create(shape.width, shape.height, shape.channels, shape.type,
                             ColorSpace::unknown, limits);
    if (!img) return img;
    std::memcpy(img->data(), stream.data(), stream.size());
    return img;
}

}  // namespace imgtool::codec
