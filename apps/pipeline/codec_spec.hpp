// The codec list of `imgtool pipeline --codecs LIST`: parsing and validating the names, mapped
// onto the project's real APIs. LIST is comma-separated; each entry is one of
//
//   jpeg[:qQ][:rdo][:progressive][:optimize][:444|422|420]
//        the project's JPEG encoder (codec/jpeg/jpeg_encoder.hpp): quality Q 1–100 (default 75),
//        trellis RDO, progressive (spectral selection), optimized Huffman tables, chroma
//        subsampling (default 4:2:0)                                              → .jpg
//   lossless | lossless-ctx | lossless-ctx-golomb
//        a lossless preset (codec/lossless/chain.hpp encode_named): the fast chain
//        choice, or context coding with rANS or with Golomb–Rice codes               → .itc
//   CHAIN
//        an explicit chain, stages rle, rle-packbits, diff, huffman, deflate joined with '+'
//        (`rle`, `diff+huffman`, `diff+rle+huffman`, ...; parse_chain's rules)      → .itc
//   png[:LEVEL]
//        libpng through the project's PNG writer (color/core/image_io.hpp), zlib LEVEL 0–9
//        (default 6, libpng's): the reference row of the lossless codecs            → .png
//   quantize:N[:METHOD][:DITHER][:SPACE]
//        colour quantization to N colours (1–256, quantize/quantizer.hpp), METHOD kmeans
//        (default), median-cut, octree, popularity; DITHER none (default), fs, bayer4, bayer8;
//        SPACE rgb (default), weighted, linear, lab — in any order after N; written as a
//        paletted PNG (quantize/paletted_png.hpp)                                   → .png
//   depth:BITS[:DITHER]
//        uniform depth reduction (quantize/depth.hpp), BITS 565, 555, 444, 332, 4444, 5551 or
//        one digit n; written as the packed frame-buffer words                   → .rgb565 ...
//   turbojpeg[:qQ][:444|422|420]
//        reference row: libjpeg-turbo's TurboJPEG API (baseline, standard tables, accurate
//        integer DCT; decoded by TurboJPEG), Q 1–100 (default 75), 4:2:0 by default   → .jpg
//   liq:N[:sS][:fs]
//        reference row: libimagequant (pngquant's library), at most N colours (1–256), speed S
//        1 (best) .. 10 (fastest), default 4 (the library's), `fs` its Floyd–Steinberg dithering
//        (default none); written as a paletted PNG like quantize                      → .png
//        Both run in the bench module imgtool_bench.so (apps/bench/pipeline_references.cpp),
//        loaded only when such a codec is listed; without it (or without the library) the row
//        reports the error and the other rows still run.
//   seq:lossless | seq:closed:STEP | seq:open:STEP          (only with --frames A:B)
//        the frame-sequence codec (codec/lossless/sequence.hpp) on the rendered frames in its
//        three TemporalModes: lossless, closed-loop and open-loop quantization of the temporal
//        differences with quantizer step STEP 1–255; keyframe interval --keyframe-interval
//        (default 8); one sequence container                                          → .itc
//        With --frames every other codec codes each frame on its own.
//
// Every name and number is checked here (ranges with the libraries' own validators), so a bad
// list is a usage error before anything runs; failures that depend on the input (JPEG of an
// image with alpha, ...) happen when the codec runs and are reported in its row.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "codec/jpeg/jpeg_encoder.hpp"
#include "codec/lossless/chain.hpp"
#include "codec/lossless/sequence.hpp"
#include "color/core/error.hpp"
#include "quantize/depth.hpp"
#include "quantize/palette.hpp"

namespace imgtool::pipeline {

// The list of the issue ("Pipelines"), run when --codecs is not given.
inline constexpr const char* kDefaultCodecs =
    "jpeg:q75,jpeg:q90,jpeg:q75:rdo,jpeg:q75:progressive,lossless,lossless-ctx,rle,diff+huffman,"
    "quantize:256:kmeans,quantize:64:median-cut:fs,depth:565,turbojpeg:q75,liq:256";

// The list of `--frames A:B` when --codecs is not given: the sequence codec in its three modes
// and the JPEG of every frame alone.
inline constexpr const char* kDefaultFrameCodecs = "seq:lossless,seq:closed:8,seq:open:8,jpeg:q75";

enum class CodecKind { jpeg, chain, png, quantize, depth, turbojpeg, liq, sequence };

struct CodecSpec {
    std::string text;  // as listed, e.g. "jpeg:q75:rdo"
    CodecKind kind = CodecKind::jpeg;
    codec::JpegEncodeOptions jpeg;                     // jpeg
    std::optional<codec::Chain> chain;                 // chain: nullopt = the `lossless` preset
    int png_level = 6;                                 // png
    quantize::QuantizeOptions quantize;                // quantize (threads are the pipeline's)
    quantize::DepthFormat depth;                       // depth
    quantize::Dither dither = quantize::Dither::none;  // depth (quantize: in `quantize`)
    // turbojpeg: quality and subsampling in `jpeg` (its other fields unused)
    int liq_colors = 256, liq_speed = 4;  // liq
    bool liq_dither = false;
    // sequence: mode and step; keyframe_interval is set by --keyframe-interval
    codec::SequenceOptions sequence;

    bool is_sequence() const { return kind == CodecKind::sequence; }
    // A reference row whose runner comes from the bench module (apps/pipeline/references.hpp).
    bool is_reference() const { return kind == CodecKind::turbojpeg || kind == CodecKind::liq; }

    // File name stem of the codec's outputs: the text with ':' replaced by '-' ("jpeg-q75-rdo").
    std::string file_stem() const;
    // Extension of the coded file, with the dot (".jpg", ".itc", ".png", ".rgb565"); depth
    // names its packed fields, which for an input of 4 channels include alpha (".rgba5658").
    std::string extension(int channels = 3) const;
    // One line saying what runs ("JPEG q75 4:2:0, trellis RDO").
    std::string description() const;
};

// One entry; invalid-argument naming the entry and, for an unknown name, the valid syntax.
Result<CodecSpec> parse_codec_spec(std::string_view text);
// The comma-separated list: every entry parsed, none empty, no two with the same file stem.
Result<std::vector<CodecSpec>> parse_codec_list(std::string_view list);

// The syntax of the entries, one per line (for --help and usage errors).
std::string codec_syntax();

}  // namespace imgtool::pipeline
