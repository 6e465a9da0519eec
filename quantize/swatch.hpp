// The palette as a picture: one square cell per entry, `columns` per row, in palette order;
// RGBA when the palette has alpha (cells keep their alpha), else RGB.
#pragma once

#include "quantize/palette.hpp"

namespace imgtool::quantize {

Result<Image> palette_swatch(const Palette& palette, int cell = 16, int columns = 16);

}  // namespace imgtool::quantize
