// Difference (predictive) coding of uint8 / uint16 images with 1–4 channels: an optional
// reversible colour transform, a predictor chosen per row, and modular zigzag residuals laid out
// in planes for the later RLE / Huffman stages. It implements:
//
//  - the PNG filter types (W3C, "Portable Network Graphics (PNG) Specification", 2nd ed.,
//    2003, section 9 "Filtering"): None, Sub (= left), Up, Average and Paeth, with PNG's
//    convention that bytes outside the image are 0; Paeth's predictor as in 9.4, ties broken
//    in the order left, up, up-left;
//  - MED, the median edge detector (fixed predictor) of LOCO-I / JPEG-LS: M. J. Weinberger,
//    G. Seroussi, G. Sapiro, "The LOCO-I Lossless Image Compression Algorithm: Principles and
//    Standardization into JPEG-LS", IEEE Trans. Image Processing 9(8):1309–1324, 2000;
//  - the reversible colour transform HP1 of JPEG-LS part 2 (ITU-T T.870 | ISO/IEC 14495-2):
//    (R − G + 2^(bits−1), G, B − G + 2^(bits−1)) modulo 2^bits, the "R−G, G, B−G" transform the
//    LOCO-I paper suggests for colour images (WebP lossless's "subtract green" is the same idea).
//
// Predictors, per channel, with neighbours of the same channel and the same row convention as
// PNG (a = left (x−1, y), b = up (x, y−1), c = up-left (x−1, y−1); samples outside the image
// are 0, so on row 0 b = c = 0 and in column 0 a = c = 0):
//     none    : 0
//     left    : a
//     up      : b
//     average : floor((a + b) / 2)
//     paeth   : p = a + b − c; the one of a, b, c nearest to p, ties in the order a, b, c
//     med     : min(a, b) if c >= max(a, b); max(a, b) if c <= min(a, b); a + b − c otherwise
// All neighbours and predictions are in the transformed (post-RCT) domain.
//
// Residual: r = (x − prediction) mod 2^bits, read as a signed value s in [−2^(bits−1),
// 2^(bits−1)) and mapped by zigzag 0, −1, 1, −2, 2, ... → 0, 1, 2, 3, 4, ...:
// z = (2·r) xor (all ones if r >= 2^(bits−1)), mod 2^bits; exactly invertible for 8 and 16 bits.
//
// RCT (DiffOptions::rct, used only for 3 or 4 channels; alpha is untouched), HP1 with the green
// plane first; h = 2^(bits−1) keeps small colour differences away from the wrap-around:
//     C0 = G,  C1 = (R − G + h) mod 2^bits,  C2 = (B − G + h) mod 2^bits,  C3 = A
//     inverse: G = C0, R = (C1 + G − h) mod 2^bits, B = (C2 + G − h) mod 2^bits
//
// Predictor choice per row (DiffOptions::fixed unset): every predictor is tried on the whole
// row (all channels); the one with the smallest sum of zigzag residuals wins, ties to the
// smaller id. With `fixed`, every row uses that predictor.
//
// ---------------------------------------------------------------------------------------------
// Serialized layout of diff_encode, for an image of W × H pixels, C channels, bytes per sample
// S (1 for uint8, 2 for uint16); all offsets in bytes, no header, nothing else:
//
//     [0, H)                     predictor id of row y at offset y: 0 none, 1 left, 2 up,
//                                3 average, 4 paeth, 5 med (other values are corrupt)
//     then for each channel k = 0 .. C−1 (after the RCT: G, R', B', A for RGB(A) with rct):
//       uint8 : plane k, W·H bytes: z(x, y) at  H + k·W·H + y·W + x
//       uint16: high plane, W·H bytes: z(x, y) >> 8   at  H + 2·k·W·H + y·W + x
//               low plane,  W·H bytes: z(x, y) & 255  at  H + (2·k + 1)·W·H + y·W + x
//
//     total = H + W·H·C·S bytes (diff_encoded_size). The sample type, size, channel count and
//     whether the RCT was applied are not stored: the container records them and passes the
//     same DiffOptions::rct to diff_decode.
// ---------------------------------------------------------------------------------------------
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "color/error.hpp"
#include "color/image.hpp"

namespace imgtool::codec {

enum class Predictor : std::uint8_t { none, left, up, average, paeth, med };
inline constexpr int kPredictorCount = 6;

// "none", "left", "up", "average", "paeth", "med".
std::string_view to_string(Predictor p);
std::optional<Predictor> parse_predictor(std::string_view name);

namespace detail {
// Branch-free min, max, abs and select on sample-sized ints (|values| < 2^30): the per-row
// loops stay free of data-dependent branches, which noisy images would mispredict, and the
// encoder's loops vectorize. (v >> 31 is all ones for negative v, arithmetic since C++20.)
constexpr int bf_min(int a, int b) { const int d = a - b; return b + (d & (d >> 31)); }
constexpr int bf_max(int a, int b) { const int d = a - b; return a - (d & (d >> 31)); }
constexpr int bf_abs(int v) { const int m = v >> 31; return (v ^ m) - m; }
// x if mask == 0, y if mask == all ones.
constexpr int bf_select(int mask, int x, int y) { return x ^ ((x ^ y) & mask); }
}  // namespace detail

// The prediction of predictor p from the neighbours a (left), b (up), c (up-left).
constexpr int predictor_value(Predictor p, int a, int b, int c) {
    using namespace detail;
    switch (p) {
        case Predictor::none: return 0;
        case Predictor::left: return a;
        case Predictor::up: return b;
        case Predictor::average: return (a + b) >> 1;
        case Predictor::paeth: {
            const int pa = bf_abs(b - c);          // |p − a| with p = a + b − c
            const int pb = bf_abs(a - c);          // |p − b|
            const int pc = bf_abs(a + b - 2 * c);  // |p − c|
            const int bc = bf_select((pc - pb) >> 31, b, c);        // pb <= pc ? b : c
            return bf_select(((pb - pa) | (pc - pa)) >> 31, a, bc);  // pa <= pb, pc ? a : bc
        }
        case Predictor::med:
            // The three cases above are median(a, b, a + b − c) = clamp(a + b − c, min, max):
            // c >= max(a, b) makes a + b − c <= min(a, b), c <= min(a, b) makes it >= max.
            return bf_min(bf_max(a + b - c, bf_min(a, b)), bf_max(a, b));
    }
    return 0;
}

// Zigzag of a residual r in [0, 2^bits) and its inverse, for bits = 8 or 16.
constexpr std::uint32_t zigzag(std::uint32_t r, int bits) {
    const std::uint32_t mask = (std::uint32_t{1} << bits) - 1;
    return ((r << 1) ^ (0u - (r >> (bits - 1)))) & mask;
}
constexpr std::uint32_t unzigzag(std::uint32_t z, int bits) {
    const std::uint32_t mask = (std::uint32_t{1} << bits) - 1;
    return ((z >> 1) ^ (0u - (z & 1u))) & mask;
}

// The RCT on one pixel's R, G, B, for bits = 8 or 16: {C0, C1, C2} and back to {R, G, B}.
constexpr std::array<std::uint32_t, 3> rct_forward(std::uint32_t r, std::uint32_t g,
                                                   std::uint32_t b, int bits) {
    const std::uint32_t mask = (std::uint32_t{1} << bits) - 1, h = std::uint32_t{1} << (bits - 1);
    return {g, (r - g + h) & mask, (b - g + h) & mask};
}
constexpr std::array<std::uint32_t, 3> rct_inverse(std::uint32_t c0, std::uint32_t c1,
                                                   std::uint32_t c2, int bits) {
    const std::uint32_t mask = (std::uint32_t{1} << bits) - 1, h = std::uint32_t{1} << (bits - 1);
    return {(c1 + c0 - h) & mask, c0, (c2 + c0 - h) & mask};
}

struct DiffOptions {
    bool rct = true;                  // apply the RCT to 3- and 4-channel images
    std::optional<Predictor> fixed;   // one predictor for every row; unset: chosen per row
};

// H + W·H·C·S, the exact size of diff_encode's output; invalid_argument for negative sizes,
// channels outside 1..4 or float samples, limit_exceeded beyond the limits or on overflow.
Result<std::size_t> diff_encoded_size(int width, int height, int channels, SampleType type,
                                      const ImageLimits& limits = {});

// The layout above. A view of float samples or with channels outside 1..4 cannot be coded and
// gives an empty vector (check with diff_encoded_size first). Any stride is fine.
std::vector<std::uint8_t> diff_encode(ConstImageView image, const DiffOptions& options);

// Inverts diff_encode. `data` must be exactly diff_encoded_size bytes and its predictor ids
// known (corrupt_data with the offset otherwise); options.rct must be the encoder's;
// options.fixed is ignored (the row bytes say which predictor each row used). The image's
// colour space is `unknown`.
Result<Image> diff_decode(std::span<const std::uint8_t> data, int width, int height,
                          int channels, SampleType type, const DiffOptions& options,
                          const ImageLimits& limits = {});

}  // namespace imgtool::codec
