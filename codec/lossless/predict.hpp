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
// All neighbours and predictions are in the transformed (post-RCT) domain. The per-sample
// kernels (predictor_value, zigzag, the RCT) are in detail/predict_kernels.hpp.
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
// smaller id. With `fixed`, every row uses that predictor. With `sampled_choice` (rows wider than
// 64 pixels), the sums are taken over columns [s, s + 32) for s = 0, 128, 256, ... only
// (column 0 excluded), which the `lossless` preset uses for speed.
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

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::codec {

enum class Predictor : std::uint8_t { none, left, up, average, paeth, med };
inline constexpr int kPredictorCount = 6;

// "none", "left", "up", "average", "paeth", "med".
std::string_view to_string(Predictor p);
std::optional<Predictor> parse_predictor(std::string_view name);

struct DiffOptions {
    bool rct = true;                  // apply the RCT to 3- and 4-channel images
    std::optional<Predictor> fixed;   // one predictor for every row; unset: chosen per row
    // Choose each row's predictor from a sample of the row (runs of 32 columns every 128) rather
    // than the whole row, when the row is wider than 64 pixels: about a quarter of the trial
    // work. The layout is the same; only which predictor wins may differ.
    bool sampled_choice = false;
    // diff_decode: use the portable scalar loops even where SSE2 ones exist (uint8 images with
    // 3 or 4 channels on x86-64), so that tests can compare the two.
    bool scalar_decode = false;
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
