// The one place every subcommand reads and writes images through: the format registry of the
// CLI. It knows, besides the formats of color/core/image_io.hpp (PNG and PNM coded directly,
// the rest through the OpenImageIO module, loaded on first use):
//   - JPEG through the project's own codec (codec/jpeg), or OpenImageIO's libjpeg with
//     --decoder oiio / --encoder oiio;
//   - the .itc container (codec/lossless/FORMAT.md) and frame sequences in it (frame 0, or
//     the frame chosen by ReadRequest::frame);
//   - paletted PNG: written by `imgtool quantize` through quantize/paletted_png (libpng), read
//     as RGB(A) like any PNG.
//
// Input format: --format when given; else, for a file, recognised by its content's signature
// (JPEG, .itc, PNG, PNM, EXR, TIFF, ...) and then by its extension; "-" (stdin) by content.
// Output format: --format when given, else the extension (.jpg/.jpeg → JPEG, .itc → container,
// .png, .exr, .tif, .ppm, ...); "-" (stdout) needs --format unless the command has a default.
// A --codec that contradicts the output's extension (--codec jpeg into x.png, a lossless chain
// into x.jpg) is a usage error, never a silent mismatch. Every write is atomic and verified
// (color/core/image_io.hpp).
#pragma once

#include <optional>
#include <string>

#include "codec/jpeg/jpeg_decoder.hpp"
#include "codec/jpeg/jpeg_encoder.hpp"
#include "color/core/image.hpp"
#include "color/core/image_io.hpp"
#include "quantize/palette.hpp"

namespace imgtool::cli {

// The formats the registry itself names (everything else is image_io's).
inline constexpr const char* kJpeg = "jpeg";
inline constexpr const char* kItc = "itc";

struct ReadRequest {
    std::string format;            // "" = by content, then extension; else e.g. png, jpeg, itc
    std::string decoder = "own";   // JPEG: "own" (codec/jpeg) or "oiio"
    codec::JpegDecodeOptions jpeg;
    int frame = 0;                 // of a frame sequence
    ImageLimits limits;
};

// What a file is, after probing.
struct ProbedFile {
    ImageInfo info;
    std::string format;  // "jpeg", "itc", "itc-sequence", or image_io's format name
    int frames = 1;
};

Result<Image> load_image(const std::string& path, const ReadRequest& request = {});
Result<ProbedFile> probe_file(const std::string& path, const ReadRequest& request = {});

struct WriteRequest {
    std::string format;               // --format: overrides the extension (needed for "-")
    std::string codec;                // --codec as given ("" = none): checked against the format
    std::string encoder = "own";      // JPEG: "own" or "oiio"
    codec::JpegEncodeOptions jpeg;    // the own JPEG encoder's options
    std::string chain = "lossless";   // the .itc container's codec chain
    WriteOptions image;               // quality, compression, ... for image_io's writers
};

// The output format of a path: WriteRequest::format, else the extension mapped to "jpeg",
// "itc" or image_io's format name; errors name the valid choices.
Result<std::string> output_format(const std::string& path, const WriteRequest& request);

// Usage errors (returned as invalid_argument) for a --codec that contradicts the format.
Status check_codec_matches(const std::string& path, const WriteRequest& request);

Status save_image(const std::string& path, ConstImageView image, const WriteRequest& request);

// A palette image: a paletted PNG (colour type 3, written by quantize/paletted_png with libpng)
// when the output is PNG, else the expanded true-colour image in the output's format.
Status save_indexed_image(const std::string& path, const quantize::IndexedImage& image,
                          const WriteRequest& request);

// For --help texts.
std::string read_formats_help();
std::string write_formats_help();

}  // namespace imgtool::cli
