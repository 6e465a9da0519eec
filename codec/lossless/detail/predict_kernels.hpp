// The per-sample kernels of difference coding (codec/lossless/predict.hpp has the formulas):
// the predictors, the zigzag map of residuals and the reversible colour transform, written
// branch-free so that the per-row loops of predict.cpp vectorize.
#pragma once

#include <array>
#include <cstdint>

#include "codec/lossless/predict.hpp"

namespace imgtool::codec {

namespace detail {
// Branch-free min, max, abs and select on sample-sized ints (|values| < 2^30): the per-row
// loops stay free of data-dependent branches, which noisy images would mispredict, and the
// encoder's loops vectorize. (v >> 31 is all ones for negative v, arithmetic since C++20.)
constexpr int bf_min(int a, int b) { const int d = a - b; return b + (d & (d >> 31)); }
constexpr int bf_max(int a, int b) { const int d = a - b; return a - (d & (d >> 31)); }
constexpr int bf_abs(int v) { const int m = v >> 31; return (v ^ m) - m; }
// x if mask == 0, y if mask == all ones.
constexpr int bf_select(int mask, int x, int y) { return x ^ ((x ^ y) & mask); }
}  // namespace detail

// The prediction of predictor p from the neighbours a (left), b (up), c (up-left).
constexpr int predictor_value(Predictor p, int a, int b, int c) {
    using namespace detail;
    switch (p) {
        case Predictor::none: return 0;
        case Predictor::left: return a;
        case Predictor::up: return b;
        case Predictor::average: return (a + b) >> 1;
        case Predictor::paeth: {
            const int pa = bf_abs(b - c);          // |p − a| with p = a + b − c
            const int pb = bf_abs(a - c);          // |p − b|
            const int pc = bf_abs(a + b - 2 * c);  // |p − c|
            const int bc = bf_select((pc - pb) >> 31, b, c);        // pb <= pc ? b : c
            return bf_select(((pb - pa) | (pc - pa)) >> 31, a, bc);  // pa <= pb, pc ? a : bc
        }
        case Predictor::med:
            // The three cases above are median(a, b, a + b − c) = clamp(a + b − c, min, max):
            // c >= max(a, b) makes a + b − c <= min(a, b), c <= min(a, b) makes it >= max.
            return bf_min(bf_max(a + b - c, bf_min(a, b)), bf_max(a, b));
    }
    return 0;
}

// Zigzag of a residual r in [0, 2^bits) and its inverse, for bits = 8 or 16.
constexpr std::uint32_t zigzag(std::uint32_t r, int bits) {
    const std::uint32_t mask = (std::uint32_t{1} << bits) - 1;
    return ((r << 1) ^ (0u - (r >> (bits - 1)))) & mask;
}
constexpr std::uint32_t unzigzag(std::uint32_t z, int bits) {
    const std::uint32_t mask = (std::uint32_t{1} << bits) - 1;
    return ((z >> 1) ^ (0u - (z & 1u))) & mask;
}

// The RCT on one pixel's R, G, B, for bits = 8 or 16: {C0, C1, C2} and back to {R, G, B}.
constexpr std::array<std::uint32_t, 3> rct_forward(std::uint32_t r, std::uint32_t g,
                                                   std::uint32_t b, int bits) {
    const std::uint32_t mask = (std::uint32_t{1} << bits) - 1, h = std::uint32_t{1} << (bits - 1);
    return {g, (r - g + h) & mask, (b - g + h) & mask};
}
constexpr std::array<std::uint32_t, 3> rct_inverse(std::uint32_t c0, std::uint32_t c1,
                                                   std::uint32_t c2, int bits) {
    const std::uint32_t mask = (std::uint32_t{1} << bits) - 1, h = std::uint32_t{1} << (bits - 1);
    return {(c1 + c0 - h) & mask, c0, (c2 + c0 - h) & mask};
}

}  // namespace imgtool::codec
