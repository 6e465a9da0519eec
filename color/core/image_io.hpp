// Reading and writing image files through OpenImageIO: PNG, JPEG, TIFF, OpenEXR, PNM, BMP, HDR,
// Targa, WebP, GIF, ... chosen by the file's extension. "-" reads stdin / writes stdout as PNM
// (binary P5/P6, 8-bit: see format_capabilities), unless the options name another format.
//
// Every write is atomic (color/core/file_io.hpp): the image is encoded in memory, written to a
// temporary file in the destination folder and renamed over the destination.
#pragma once

#include <cstdint>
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
Result<Image> read_image(const std::string& path, const ReadOptions& options = {});
// Decode an in-memory file; `name` gives the format by its extension or OIIO format name and
// appears in error messages.
Result<Image> decode_image(std::span<const std::uint8_t> bytes, const std::string& name,
                           const ReadOptions& options = {});

Status write_image(const std::string& path, ConstImageView image,
                   const WriteOptions& options = {});
// Encode into memory; `name` gives the format as for write_image.
Result<std::vector<std::uint8_t>> encode_image(ConstImageView image, const std::string& name,
                                               const WriteOptions& options = {});

}  // namespace imgtool
