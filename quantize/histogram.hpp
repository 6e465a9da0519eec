// The distinct colours of an 8-bit RGB(A) image with their pixel counts: the weighted point set
// every palette method works on (a photograph of 0.4 MP has ~10^5 distinct colours, so methods
// run on far fewer points than pixels).
#pragma once

#include <cstdint>
#include <vector>

#include "color/core/image.hpp"
#include "quantize/palette.hpp"

namespace imgtool::quantize {

struct ColorHistogram {
    std::vector<std::uint32_t> keys;    // pack_key of each distinct colour, ascending
    std::vector<std::uint32_t> counts;  // pixels of that colour
    bool has_alpha = false;             // the image has an alpha channel
    std::uint64_t pixels = 0;
    std::size_t size() const { return keys.size(); }
};

// All pixel keys of a uint8 RGB or RGBA view, row-major (RGB pixels get a = 255).
std::vector<std::uint32_t> pixel_keys(ConstImageView rgb8);

// Distinct colours by an LSD radix sort of the pixel keys (only the bytes that vary are
// sorted), then counting runs. Requires a uint8 RGB or RGBA view.
ColorHistogram build_histogram(ConstImageView rgb8);
ColorHistogram histogram_of_keys(std::vector<std::uint32_t> keys, bool has_alpha);

}  // namespace imgtool::quantize
