// Context-modelled lossless coding of uint8 / uint16 images with 1–4 channels: the `ctx` stage of
// the codec chains (codec/lossless/chain.hpp) and the `lossless-ctx` preset. It follows LOCO-I /
// JPEG-LS (ITU-T T.87 | ISO/IEC 14495-1, Annex A; M. J. Weinberger, G. Seroussi, G. Sapiro,
// IEEE Trans. Image Processing 9(8), 2000) and adds a stronger entropy coder:
//
//  - reversible colour transform per image (none, subtract-green G, R−G, B−G as in JPEG-LS
//    part 2's HP1 but without the modulo, or YCoCg-R by lifting: H. S. Malvar, G. J. Sullivan,
//    "YCoCg-R: a color space with RGB reversibility and low dynamic range", JVT-I014, 2003),
//    chosen by the encoder from the MED residuals of a sample of rows when not fixed;
//  - per sample and channel: the neighbours a (left), b (up), c (up-left), d (up-right) with
//    T.87's border rules (A.2.1: b = c = d = 0 on the first row, a = b and c = the first sample
//    two rows up in the first column, d = b in the last column);
//  - context Q from the quantised local gradients d − b, b − c, c − a (A.3.3, thresholds T1–T3
//    from MAXVAL as in C.2.4.1.1.1), merged by sign (A.3.4): 365 contexts per channel;
//  - the MED prediction (A.4.1), corrected by the context's bias C[Q] (A.4.2) and clamped;
//    the residual negated for negative contexts and reduced modulo the plane's range (A.4.5);
//    the context statistics A, B, C, N updated and halved at N = 64 (A.6);
//  - run mode (A.7) where the gradients of every channel are 0 (a = b = c = d): the number of
//    following pixels equal to the left one is coded, up to the end of the row; the pixel that
//    ends a run is coded in regular mode (where T.87 has a separate run-interruption coding);
//  - entropy coding, one of:
//      golomb: T.87's adaptive limited-length Golomb–Rice code with k from A[Q] / N[Q] (A.5) and
//              its run-length code with the J table (A.7.1), single pass, one bit stream;
//      ans:    static rANS (codec/entropy/rans.hpp) over a hybrid-integer token of the mapped
//              residual (values below 16 as themselves, above as exponent and first mantissa
//              bit, the rest raw), in a context of the channel and of the local activity
//              |d − b| + |b − c| + |c − a| + 2|e_a| + |e_b| + (|e_c| + |e_d|) / 2 (the magnitudes of
//              the neighbours' residuals, after CALIC's error energy: X. Wu, N. Memon,
//              "Context-based, adaptive, lossless image coding", IEEE Trans. Communications
//              45(4), 1997); 24 activity classes per channel; one rANS state per channel, the frequency tables measured
//              on the image and stored with it.
//
// Stream layout (all multi-byte integers little-endian):
//     0      u8   version = 1
//     1      u8   entropy: 0 golomb, 1 ans
//     2      u8   transform: 0 none, 1 subtract-green, 2 ycocg-r (3 or 4 channels only)
//     3      u8   flags: bit 0 run mode; bit 1 temporal (predicts from a reference frame the
//                  decoder must be given); other bits 0
//     golomb: 4.. the bit stream (MSB first), padded with zero bits to a byte
//     ans:    4.. one bit stream, padded to a byte: per channel a 24-bit mask (MSB = activity
//                 class 0) of the classes that start a new table — consecutive classes share a
//                 table, the grouping chosen by the encoder to minimise table plus coded bits —
//                 then the frequency tables of every group in order and the run context's table
//                 (rans.hpp's compact form)
//             then u64 n, then n bytes of rANS stream (C states), then the raw bits (MSB first)
// Temporal prediction (flag bit 1; frame sequences): with a reference frame R of the same shape,
// the prediction is the mix (P_s · E_t² + P_t · E_s²) / (E_s² + E_t²), rounded, of the spatial
// MED P_s and the temporal P_t = R(x) + MED(a − R(a), b − R(b), c − R(c)), where E_s and E_t are
// 1 plus the sum of each one's absolute errors at the left, upper and upper-left neighbours
// (weights inverse to the squared local errors); no bias correction is added (the statistics
// of the gradient contexts would move predictions that are often exact).
// Planes after the transform, per channel (M = 2^bits − 1): G or Y in [0, M]; R − G, B − G, Co,
// Cg in [−M, M]; alpha in [0, M]. The planes are coded pixel by pixel, channels interleaved.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::codec {

enum class CtxEntropy : std::uint8_t { golomb = 0, ans = 1 };
enum class CtxTransform : std::uint8_t { none = 0, subtract_green = 1, ycocg_r = 2 };

struct CtxOptions {
    CtxEntropy entropy = CtxEntropy::ans;
    std::optional<CtxTransform> transform;  // unset: chosen per image (3–4 channels)
    bool run_mode = true;
};

// The stream above; invalid_argument for float samples, empty images or channels outside 1..4;
// with a non-empty `reference` (same shape and type, else size_mismatch), temporal prediction.
Result<std::vector<std::uint8_t>> ctx_encode(ConstImageView image, const CtxOptions& options = {},
                                             ConstImageView reference = {});

// Inverts ctx_encode for an image of the given shape (corrupt_data with the offset or stage on
// damage; every byte is treated as hostile; allocation bounded by the shape).
// A temporal stream needs the encoder's reference (corrupt_data without one).
Result<Image> ctx_decode(std::span<const std::uint8_t> data, int width, int height, int channels,
                         SampleType type, const ImageLimits& limits = {}, ConstImageView reference = {});

}  // namespace imgtool::codec
