// PNG read and written with libpng directly (W3C PNG 2nd ed.), so that the most common image
// format never loads OpenImageIO.
//
// Reading: every colour type and bit depth; palettes expand to RGB (RGBA with tRNS), grey below
// 8 bits to 8, tRNS on grey/RGB to an alpha channel; 16-bit samples stay uint16. Interlaced
// files are deinterlaced. The tag: imgtool's own tEXt chunk "imgtool:ColorSpace" when present,
// else sRGB for an sRGB chunk or for a file without colour chunks (what OpenImageIO assumes too),
// linear-srgb for gAMA 1.0, unknown for any other gAMA. libpng refuses CRC errors in critical
// chunks, truncation and oversized rows; width and height are checked against ImageLimits
// before a buffer is allocated, and no chunk may ask for more memory than the file's size plus
// 1 MB (at most 64 MB), nor may a file hold more than 1000 ancillary chunks.
// Writing: 1–4 channels of uint8 or uint16, zlib level 6 (or "zip:N"/"N" in
// WriteOptions::compression), libpng's adaptive filters; the tag goes into a tEXt chunk, plus
// sRGB/gAMA/cHRM for srgb and gAMA 1.0 for linear-srgb.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "color/core/image.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::detail {

// The 8-byte PNG signature.
bool looks_like_png(std::span<const std::uint8_t> bytes);

Result<ImageInfo> png_probe(std::span<const std::uint8_t> bytes, const std::string& name,
                            const ImageLimits& limits);
Result<Image> png_decode(std::span<const std::uint8_t> bytes, const std::string& name,
                         const ImageLimits& limits);
Result<std::vector<std::uint8_t>> png_encode(ConstImageView image, const std::string& name,
                                             const WriteOptions& options);

}  // namespace imgtool::detail
