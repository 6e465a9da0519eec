// Uniform depth reduction: every channel keeps n bits (HighColor RGB565/RGB555, RGB444, RGB332,
// n bits per channel), with correct rounding both ways:
//   q  = floor(v · (2^n − 1) / 255 + 1/2)      (the nearest of the 2^n levels)
//   v' = floor(q · 255 / (2^n − 1) + 1/2)      (the level expanded back to 8 bits)
// computed in integers. Dithering spreads one level step (255 / (2^n − 1)) per channel.
#pragma once

#include <cstdint>
#include <string_view>

#include "quantize/palette.hpp"

namespace imgtool::quantize {

struct DepthFormat {
    int r = 8, g = 8, b = 8, a = 8;  // bits per channel, 1..8 (alpha 8 = kept as is)
};

// "565", "555", "444", "332", "4444", "5551", or one digit "n" (n bits per colour channel).
Result<DepthFormat> parse_depth(std::string_view text);
// "565", "4444", ...
std::string depth_name(const DepthFormat& f);

constexpr std::uint8_t reduce_bits(std::uint8_t v, int bits) {
    const unsigned levels = (1u << bits) - 1;
    return std::uint8_t((2u * v * levels + 255u) / 510u);
}
constexpr std::uint8_t expand_bits(std::uint8_t q, int bits) {
    const unsigned levels = (1u << bits) - 1;
    return std::uint8_t((510u * q + levels) / (2u * levels));
}

// RGB565 as stored by frame buffers: R in bits 15–11, G in 10–5, B in 4–0.
constexpr std::uint16_t pack_rgb565(Rgba8 c) {
    return std::uint16_t(reduce_bits(c.r, 5) << 11 | reduce_bits(c.g, 6) << 5 | reduce_bits(c.b, 5));
}
constexpr Rgba8 unpack_rgb565(std::uint16_t p) {
    return {expand_bits(std::uint8_t(p >> 11), 5), expand_bits(std::uint8_t((p >> 5) & 63), 6),
            expand_bits(std::uint8_t(p & 31), 5), 255};
}

// The nearest representable colour of a format, expanded back to 8 bits.
Rgba8 reduce_color(Rgba8 c, const DepthFormat& f);

// The image with every channel reduced (any input type/layout; grey becomes RGB): uint8 RGB,
// or RGBA when the input has alpha.
Result<Image> reduce_depth(ConstImageView src, const DepthFormat& format, Dither dither,
                           int threads = 1);

}  // namespace imgtool::quantize
