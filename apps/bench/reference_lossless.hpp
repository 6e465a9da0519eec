// Reference lossless image coders of `imgtool bench codec --lossless`, beside libpng, QOI and
// zlib (reference_codecs.hpp): JPEG-LS by CharLS (ITU-T T.87, reference_charls.cpp), lossless
// WebP by libwebp (reference_webp.cpp) and lossless JPEG XL by libjxl (reference_jxl.cpp). Each
// library is found by pkg-config at configure time and compiled in only when present
// (IMGTOOL_HAVE_CHARLS, _WEBP, _JXL); without it, its *_available() is false and its coder's
// encode() returns an error. Every coder encodes to memory, decodes into a buffer it keeps
// (one thread, the library's own entry points) and is run through measure_codec (harness.hpp),
// which checks each decode against the input.
#pragma once

#include <string>
#include <vector>

#include "apps/bench/harness.hpp"
#include "color/core/image.hpp"

namespace imgtool::bench {

// ---- CharLS: JPEG-LS, near-lossless 0 ------------------------------------------------------
bool charls_available();
enum class CharlsInterleave { line, sample };
// 8-bit grey (no colour transform) or RGB (the HP1 transform of CharLS, R−G, G, B−G, stored in
// an APP8 marker, so the decoder inverts it itself); other layouts give an encode error.
CoderPair charls_coder(ConstImageView image, CharlsInterleave interleave);

// ---- libwebp: lossless WebP ----------------------------------------------------------------
bool webp_available();
// 8-bit RGB or RGBA. WebPConfig lossless = 1, method 4, quality 75 (libwebp's defaults for the
// effort), exact = 1 (keep RGB under transparent alpha); decoded by WebPDecodeRGB(A)Into.
CoderPair webp_coder(ConstImageView image);

// ---- libjxl: lossless JPEG XL --------------------------------------------------------------
bool jxl_available();
// 8-bit grey, grey+alpha, RGB or RGBA; JxlEncoderSetFrameLossless at `effort` (1–9), no parallel
// runner; decoded by JxlDecoder to the same interleaved 8-bit layout.
CoderPair jxl_coder(ConstImageView image, int effort);

// One reference row: its variant name in the records ("jpeg-ls", "webp", "jxl-e7"), the library
// named in `measured.name` and the coder.
struct ReferenceCoder {
    std::string variant;
    std::string library;
    CoderPair coder;
};

// The reference coders of this section that were compiled in and can code `image` (8-bit; WebP
// needs 3 or 4 channels), in the bench's row order. CharLS runs line-interleaved: measured once
// against sample interleave (`--references jpeg-ls,jpeg-ls-sample`, 2026-12-22) it was both
// smaller and faster, 9.833 vs 9.895 bpp and 11.1 vs 8.0 encode MP/s on data/images, 2.659 vs
// 2.899 bpp and 32.7 vs 24.7 MP/s on data/synthetic.
std::vector<ReferenceCoder> lossless_references(ConstImageView image);

}  // namespace imgtool::bench
