// The core of `imgtool pipeline`: one codec run on one 8-bit image — encode, decode, compare
// with the input, time — returning a record. A codec is a pair of functions (CodecRunner), so
// that a caller with other coders, such as the bench module with its reference libraries
// (TurboJPEG, libimagequant; apps/bench/), can run them through the same path and get rows
// measured the same way; make_runner() builds the runner of a parsed codec name.
//
// Metrics of a record (all between the 8-bit sRGB input and the decoded image):
//   PSNR     10·log10(255² / MSE) over all samples (color/core/metrics.hpp); +inf when equal
//   SSIM     mean SSIM on luma of Wang, Bovik, Sheikh & Simoncelli (2004), 11×11 Gaussian
//            window σ = 1.5 (color/core/metrics.hpp)
//   ΔE00     CIEDE2000 (CIE 142-2001, after Sharma, Wu & Dalal 2005) per pixel, both images
//            read as sRGB, L*a*b* D65 (color/image_difference.hpp): mean, 95th percentile,
//            maximum, and the per-pixel map the error image is drawn from
// Times are one run each, wall clock, in memory (file I/O excluded): a pipeline, not a
// benchmark (`imgtool bench codec` / `bench quantize` measure medians).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "apps/pipeline/codec_spec.hpp"
#include "codec/lossless/chain.hpp"
#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::pipeline {

struct CodecRunner {
    std::string name;         // the row's name ("jpeg:q75")
    std::string extension;    // of the coded file, with the dot
    std::string description;  // what runs
    // The coded file's bytes for an 8-bit sRGB RGB(A) image.
    std::function<Result<std::vector<std::uint8_t>>(ConstImageView)> encode;
    // The decoded image (uint8, the input's width and height); `shape` is the input's, for
    // representations that do not store it (packed words).
    std::function<Result<Image>(std::span<const std::uint8_t>, const codec::ImageShape& shape)>
        decode;
};

// The runner of a parsed codec; `threads` is given to the quantizers (0 = all cores; their
// output is the same for any count). The coded bytes are exactly what make_runner's users write:
//   jpeg      the JFIF file of codec/jpeg/jpeg_encoder.hpp; decoded by codec/jpeg/jpeg_decoder
//   chain     the .itc container (codec/lossless/container.hpp) of the chain or the preset
//   png       the PNG file of color/core/image_io.hpp encode_image (libpng) at the zlib level
//   quantize  the paletted PNG of quantize/paletted_png.hpp (colour type 3, PLTE, bit depth by
//             palette size): "bytes" of the row = that file; decoding reads it back with libpng
//             and expands the palette to RGB(A)
//   depth     the packed frame-buffer words: per pixel the fields R, G, B (and, for an image with
//             alpha, A: the format's bits, 8 when the format keeps it) from the high bits
//             down, as pack_rgb565 packs 565, in the fewest whole bytes, little-endian, rows
//             top to bottom, no header (565: 2 bytes per pixel, 332: 1); decoding expands every
//             field back to 8 bits (quantize/depth.hpp expand_bits)
// `channels` is the input's (3 or 4): it decides the packed depth layout's extension.
// The reference kinds (turbojpeg, liq) come from the bench module (references.hpp
// reference_runner: loaded on first use; when it cannot be, the row's encode says why). The
// sequence kind codes frames, not one image: its runner's encode returns an error saying so
// (frames.hpp run_sequence_codec codes it).
CodecRunner make_runner(const CodecSpec& spec, int threads, int channels = 3);

// A PNG file (plain or paletted) decoded by libpng, the palette expanded; an RGB result for an
// RGBA `shape` gets opaque alpha (a palette without tRNS). What the png, quantize and liq rows
// decode with.
Result<Image> decode_png_rgb(std::span<const std::uint8_t> bytes, const codec::ImageShape& shape);

struct CodecRecord {
    std::string codec, extension, description;
    std::optional<Error> error;  // set: the row failed
    std::string failed_stage;    // "encode", "decode", "compare" (or the caller's, "write")
    std::vector<std::uint8_t> coded;
    Image decoded;      // uint8, the input's size
    Image delta_e_map;  // float32, 1 channel: ΔE00 per pixel (when asked for)
    double bits_per_pixel = 0;
    double psnr_db = 0, ssim = 0;
    double delta_e_mean = 0, delta_e_p95 = 0, delta_e_max = 0;
    double encode_s = 0, decode_s = 0;
    bool exact = false;  // decoded == input, sample for sample

    bool ok() const { return !error.has_value(); }
};

// `input`: uint8 RGB or RGBA, sRGB. A failure at any stage is returned in the record, never
// thrown (an exception from a coder is caught and recorded as well).
CodecRecord run_codec(ConstImageView input, const CodecRunner& runner, bool want_map = true);

}  // namespace imgtool::pipeline
