// Colour quantization of a whole image: distinct colours (histogram), palette by the chosen
// method in the chosen distance space, exact nearest-entry mapping with the chosen dithering.
// An image with no more distinct colours than the palette size keeps exactly its colours.
#pragma once

#include "quantize/palette.hpp"

namespace imgtool::quantize {

struct QuantizeInfo {
    std::size_t distinct_colors = 0;  // in the input
    bool exact = false;               // the palette holds every input colour
    int kmeans_iterations = 0;
};

// The palette only (any input type/layout, see to_rgb8).
Result<Palette> build_palette(ConstImageView src, const QuantizeOptions& options,
                              QuantizeInfo* info = nullptr);

// Palette plus mapping.
Result<IndexedImage> quantize_image(ConstImageView src, const QuantizeOptions& options,
                                    QuantizeInfo* info = nullptr);

}  // namespace imgtool::quantize
