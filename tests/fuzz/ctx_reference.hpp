// The reference frame fuzz_ctx passes to the decoder for temporal streams, and make_corpus codes
// its temporal seeds against: a fixed pattern of the requested shape.
#pragma once

#include <cstdint>
#include <utility>

#include "color/core/image.hpp"

inline imgtool::Image ctx_fuzz_reference(int w, int h, int c, imgtool::SampleType type) {
    auto made = imgtool::Image::create(w, h, c, type);
    imgtool::Image img = std::move(*made);
    const int maxv = type == imgtool::SampleType::uint16 ? 65535 : 255;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int k = 0; k < c; ++k) {
                const int v = (x * 37 + y * 11 + k * 50) % (maxv + 1);
                const std::size_t i = std::size_t(x) * std::size_t(c) + std::size_t(k);
                if (type == imgtool::SampleType::uint16) {
                    img.row_as<std::uint16_t>(y)[i] = std::uint16_t(v * 257 % 65536);
                } else {
                    img.row_as<std::uint8_t>(y)[i] = std::uint8_t(v);
                }
            }
        }
    }
    return img;
}
