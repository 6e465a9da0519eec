// Mapping an image onto a given palette: every pixel (or its dithered target) gets the index of
// the exactly nearest entry in the distance space (k-d tree behind a colour cache).
#pragma once

#include "quantize/palette.hpp"

namespace imgtool::quantize {

// src: uint8 RGB or RGBA (other types and layouts: invalid-argument). The palette must hold
// 1..256 entries.
Result<IndexedImage> remap(ConstImageView src, const Palette& palette, Space space,
                           Dither dither, int threads = 1);

// The ordered-dither amplitude for a palette: the mean distance from each entry to its nearest
// other entry in encoded RGB, divided by √3 (per channel); 0 for a single entry.
float palette_spread(const Palette& palette);

}  // namespace imgtool::quantize
