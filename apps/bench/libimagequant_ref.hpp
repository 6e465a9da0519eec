// libimagequant (pngquant's library) as the in-process reference of `imgtool bench quantize`:
// palette of at most N colours at a given speed (1 = slowest/best .. 10 = fastest), remapped
// with or without its Floyd–Steinberg dithering.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "apps/bench/harness.hpp"
#include "color/core/image.hpp"

namespace imgtool::bench {

bool libimagequant_available();

struct LiqInput {
    std::vector<std::uint8_t> rgba;  // packed RGBA, what liq_image_create_rgba takes
    int width = 0, height = 0;
};
// rgb8: uint8 RGB or RGBA.
LiqInput make_liq_input(ConstImageView rgb8);

// Quantizes and remaps; the result has the channels of `channels` (3 or 4). nullopt on failure.
std::optional<std::vector<std::uint8_t>> liq_quantize(const LiqInput& in, int colors, int speed,
                                                      bool dither, int channels,
                                                      int* palette_size = nullptr);

// liq_quantize as a CoderPair for measure_codec: encode() quantizes and remaps `in` (the input
// frame it is given must be the image `in` was made from; `in` must outlive the coder) and keeps
// the pixels, laid out as `like` (no byte form: size 0); decode() shows them. `palette_size`,
// when given, receives the palette's size at every encode.
CoderPair liq_coder(const LiqInput& in, ConstImageView like, int colors, int speed, bool dither,
                    int* palette_size = nullptr);

}  // namespace imgtool::bench
