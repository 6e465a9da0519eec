// Reference lossless coders the codec bench runs in the same process: libpng at a chosen zlib
// level (full libpng API, to memory), QOI (libqoi-dev's qoi.h, when installed) and raw zlib on
// the interleaved samples. Each returns the encoded bytes or decodes them into a buffer; the
// *_coder functions wrap them as CoderPairs for measure_codec (apps/bench/harness.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "apps/bench/harness.hpp"
#include "color/core/image.hpp"

namespace imgtool::bench {

// 8-bit images only (1–4 channels); nullopt on failure.
std::optional<std::vector<std::uint8_t>> png_encode(ConstImageView image, int zlib_level);
bool png_decode(const std::vector<std::uint8_t>& png, int channels, std::vector<std::uint8_t>& out);

bool qoi_available();
// 8-bit RGB or RGBA only.
std::optional<std::vector<std::uint8_t>> qoi_encode_image(ConstImageView image);
bool qoi_decode_image(const std::vector<std::uint8_t>& qoi, int channels,
                      std::vector<std::uint8_t>& out);

// Coders of `image` (its layout is what the decoders fill): libpng at a zlib level, QOI, and
// zlib (codec/lossless/deflate.hpp) on the packed samples of any sample type.
CoderPair png_coder(ConstImageView image, int zlib_level);
CoderPair qoi_coder(ConstImageView image);
CoderPair zlib_coder(ConstImageView image, int level);

}  // namespace imgtool::bench
