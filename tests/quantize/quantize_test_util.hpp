// Helpers of the quantize tests: small synthetic images with a known set of colours.
#pragma once

#include <cstdint>
#include <set>
#include <vector>

#include "quantize/palette.hpp"

namespace imgtool::quantize::test {

// An 8-bit image with `channels` (3 or 4) whose pixels cycle pseudo-randomly through `colors`.
Image image_of_colors(int width, int height, int channels, const std::vector<Rgba8>& colors,
                      std::uint32_t seed = 1);
// `n` distinct pseudo-random colours (opaque unless `alpha`).
std::vector<Rgba8> random_colors(int n, bool alpha, std::uint32_t seed = 7);
// The set of pixel colours of an 8-bit RGB(A) view.
std::set<std::uint32_t> colors_of(ConstImageView v);
// A crop of a Kodak image as 8-bit RGB (test failure when it cannot be read).
Image kodak_crop(const char* name, int width, int height);

}  // namespace imgtool::quantize::test
