// Invariant checks for the fuzz harnesses: a violated invariant aborts, which libFuzzer reports
// as a crash (and saves the input) and which fails the corpus replay under CTest.
#pragma once

#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond)                                                                      \
    do {                                                                                      \
        if (!(cond)) {                                                                        \
            std::fprintf(stderr, "%s:%d: fuzz invariant violated: %s\n", __FILE__, __LINE__, \
                         #cond);                                                              \
            std::abort();                                                                     \
        }                                                                                     \
    } while (0)

#include <cstdint>

#include "color/core/image.hpp"

// The invariants of every successfully decoded image: a non-empty size within the harness's
// pixel limit, 1..4 channels, and packed storage of exactly width·height·channels samples.
inline void fuzz_check_decoded_image(const imgtool::Image& img, std::uint64_t max_pixels) {
    FUZZ_CHECK(img.width() > 0 && img.height() > 0);
    FUZZ_CHECK(img.channels() >= 1 && img.channels() <= 4);
    FUZZ_CHECK(std::uint64_t(img.width()) * std::uint64_t(img.height()) <= max_pixels);
    FUZZ_CHECK(img.size_bytes() == std::size_t(img.width()) * std::size_t(img.height()) *
                                       std::size_t(img.channels()) * imgtool::sample_bytes(img.type()));
}

// The selector bytes of the image-stream harnesses (fuzz_diff, fuzz_ctx): byte 0 → width =
// b0 mod 65, byte 1 → height = b1 mod 65, byte 2 → bits 0..1 channels − 1, bit 2 uint16 (else
// uint8), bit 3 a harness-specific flag. Needs size ≥ 3.
struct FuzzImageShape {
    int width, height, channels;
    imgtool::SampleType type;
    bool flag;
};
inline FuzzImageShape fuzz_image_shape(const std::uint8_t* data) {
    return {data[0] % 65, data[1] % 65, (data[2] & 3) + 1,
            (data[2] & 4) ? imgtool::SampleType::uint16 : imgtool::SampleType::uint8, (data[2] & 8) != 0};
}
