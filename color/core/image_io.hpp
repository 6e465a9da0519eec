// Reading and writing image files: PNG (libpng, detail/png_io.hpp) and PNM (imgtool's own,
// detail/pnm_io.hpp) directly; every other format OpenImageIO has here (JPEG, TIFF, OpenEXR,
// BMP, HDR, Targa, WebP, GIF, ...) through the OpenImageIO module, loaded on first use
// (detail/oiio_backend.hpp), so a process that only touches PNG and PNM never loads OIIO's
// dependency stack. The format is chosen by the options, else the file's extension, else (for
// reading, and for "-" = stdin) by the content's signature. "-" writes PNM to stdout unless the
// options name another format.
//
// Every write is atomic and verified (color/core/file_io.hpp): the image is encoded, written to
// a temporary file in the destination folder whose every write(2), flush and close is checked —
// files written by OIIO are decoded again before they count — and only then renamed over the
// destination. A failed write leaves the old file intact and no temporary file behind.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "color/core/image.hpp"

namespace imgtool {

struct ReadOptions {
    ImageLimits limits;
    std::string format;  // OIIO format name or extension ("png", "pnm"); empty: from the path
};

struct WriteOptions {
    std::string format;       // OIIO format name or extension; empty: from the path's extension
    int quality = 95;         // JPEG / WebP quality 1–100
    std::string compression;  // OIIO "compression" attribute ("zip", "piz", "lzw", ...); optional
    bool fsync = true;        // see AtomicWriteOptions
};

// What the header of a file says, without decoding its pixels.
struct ImageInfo {
    int width = 0, height = 0;
    int file_channels = 0;             // channels in the file
    int channels = 0;                  // channels read_image will return (≤ 4)
    std::vector<std::string> channel_names;  // as stored in the file
    std::string file_sample_type;      // the file's own type: "uint8", "half", "float", ...
    SampleType type = SampleType::uint8;  // what read_image returns
    int bits_per_sample = 0;           // 1, 2, 4, 8, 16, 32 as stored
    ColorSpace color_space = ColorSpace::unknown;
    std::string format;                // OIIO format name: "png", "jpeg", "openexr", ...
    std::uint64_t file_bytes = 0;
    int subimages = 1;
};

// Sample types and channel layouts a format can store: write_image converts to the nearest
// supported type (float -> uint16 -> uint8, clamping) and refuses channel layouts it cannot
// store rather than dropping alpha silently.
struct FormatCapabilities {
    std::string name;       // OIIO format name ("png", "openexr", "pnm", ...)
    std::string extension;  // the extension it was chosen by ("png", "exr", "pgm", ...)
    bool uint8 = true, uint16 = false, float32 = false;
    bool gray = true, alpha = true;
    bool rgb_only = false;  // HDR: exactly 3 channels
};
Result<FormatCapabilities> format_capabilities(const std::string& path_or_format);
// The sample type write_image stores for `type` in that format.
SampleType storable_type(const FormatCapabilities& caps, SampleType type);

Result<ImageInfo> probe_image(const std::string& path, const ReadOptions& options = {});
// The same for a file already in memory (stdin); `name` appears in errors.
Result<ImageInfo> probe_image_data(std::span<const std::uint8_t> bytes, const std::string& name,
                                   const ReadOptions& options = {});
Result<Image> read_image(const std::string& path, const ReadOptions& options = {});
// Decode an in-memory file; `name` gives the format by its extension or OIIO format name and
// appears in error messages.
Result<Image> decode_image(std::span<const std::uint8_t> bytes, const std::string& name,
                           const ReadOptions& options = {});

Status write_image(const std::string& path, ConstImageView image,
                   const WriteOptions& options = {});

// An image of any number of named float channels (a render with AOVs: R, G, B, Z, N.x, ...),
// interleaved, for OpenEXR, which stores them all; `half` marks channels stored as half floats.
struct LayeredImage {
    int width = 0, height = 0;
    std::vector<std::string> channel_names;
    std::vector<bool> half;
    std::vector<float> samples;  // width · height · channel_names.size(), pixel-interleaved
    ColorSpace color_space = ColorSpace::linear_srgb;
    std::string compression = "zip";
    std::string software = "imgtool";
};
// Writes an OpenEXR file (the path's extension must be .exr) atomically, verified like
// write_image.
Status write_layered_exr(const std::string& path, const LayeredImage& image);

// True when the format is coded without OpenImageIO (png, pnm); for tests and diagnostics.
bool is_native_format(const std::string& format_name);
// True once the OpenImageIO module has been loaded in this process.
bool oiio_module_loaded();
// Encode into memory; `name` gives the format as for write_image.
Result<std::vector<std::uint8_t>> encode_image(ConstImageView image, const std::string& name,
                                               const WriteOptions& options = {});

}  // namespace imgtool
