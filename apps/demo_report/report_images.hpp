// Pictures of the demo's report, made small enough to embed: a crop of a decoded image (shown
// enlarged, pixel for pixel, where the codecs' artefacts are visible) and a reduced error map
// that keeps every peak — each output pixel is the maximum ΔE00 over its k×k block, so a
// one-pixel error never disappears by averaging — drawn through the pipeline's fixed ramp
// (apps/pipeline/error_map.hpp).
#pragma once

#include "color/core/error.hpp"
#include "color/core/image.hpp"

namespace imgtool::cli::demo_page {

// The w×h region centred on (cx, cy) (clamped into the image; the whole image when smaller).
Result<Image> crop(ConstImageView image, int cx, int cy, int w, int h);

// The point of the image where the error map `delta_e` (float, 1 channel) has its largest
// sum over a w×h window (the crop that shows the most error); the centre for an empty map.
std::pair<int, int> worst_window_centre(ConstImageView delta_e, int w, int h);

// The heat image of `delta_e` reduced by max-pooling k×k blocks, k = ceil(width / max_width)
// (k = 1 when it fits): uint8 RGB, sRGB.
Result<Image> reduced_error_map(ConstImageView delta_e, int max_width);

}  // namespace imgtool::cli::demo_page
