// Paletted PNG output through libpng (PNG spec, ISO/IEC 15948: colour type 3 with PLTE; tRNS
// with one alpha per entry up to the last translucent one; bit depth 1, 2, 4 or 8, the smallest
// that holds the palette). OpenImageIO cannot write paletted PNGs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "quantize/palette.hpp"

namespace imgtool::quantize {

// 1 for ≤ 2 entries, 2 for ≤ 4, 4 for ≤ 16, else 8.
int png_bit_depth(int palette_size);

// The PNG file in memory. Entries with alpha < 255 are moved to the front (and the indices
// renumbered) so tRNS stays short; the decoded pixels are the same.
Result<std::vector<std::uint8_t>> encode_paletted_png(const IndexedImage& image);

// Encodes and writes atomically (color/core/file_io.hpp: temporary file, fsync, rename).
Status write_paletted_png(const std::string& path, const IndexedImage& image);

}  // namespace imgtool::quantize
