// Trellis quantization; see jpeg_trellis.hpp.
#include "codec/jpeg/detail/jpeg_trellis.hpp"

#include <cmath>
#include <limits>

#include "codec/jpeg/detail/jpeg_huffman.hpp"
#include "codec/jpeg/jpeg_tables.hpp"

namespace imgtool::codec::jpeg {

namespace {

// Bits of a symbol without a code in the current table (the final table will get one).
constexpr double kMissingCodeBits = 18;

double code_bits(const TrellisParams& p, int symbol) {
    const int len = p.ac_length[symbol];
    return len ? len : kMissingCodeBits;
}

}  // namespace

double trellis_lambda(const std::uint16_t quant[64], double alpha) {
    double sum = 0;
    for (int i = 1; i < 64; ++i) sum += quant[kZigzag[i]];
    const double mean = sum / 63;
    return alpha * mean * mean;
}

void trellis_quantize(const std::int32_t fdct8[64], const std::uint16_t quant[64],
                      const TrellisParams& p, std::int16_t out[64]) {
    double c[64], q[64];
    for (int k = 0; k < 64; ++k) {
        c[k] = fdct8[kZigzag[k]] / 8.0;
        q[k] = quant[kZigzag[k]];
    }
    // DC: libjpeg's rounding.
    {
        const std::int32_t v = fdct8[0], d = quant[0] * 8;
        out[0] = static_cast<std::int16_t>(v < 0 ? -((d / 2 - v) / d) : (v + d / 2) / d);
    }
    // zd[k] = squared error of zeroing coefficients 1..k.
    double zd[64];
    zd[0] = 0;
    for (int k = 1; k < 64; ++k) zd[k] = zd[k - 1] + c[k] * c[k];

    constexpr double kInf = std::numeric_limits<double>::infinity();
    double best[64];     // best cost of coefficients 1..k with coefficient k the last nonzero
    int prev[64];        // the nonzero position before k (0 = none)
    int value[64];       // the value chosen at k
    best[0] = 0;
    const double zrl_bits = code_bits(p, 0xF0);
    for (int k = 1; k < 64; ++k) {
        best[k] = kInf;
        const double a = std::abs(c[k]) / q[k];
        const int rounded = static_cast<int>(a + 0.5);
        if (rounded == 0) continue;  // only zero: k is never the last nonzero
        const int sign = c[k] < 0 ? -1 : 1;
        for (int cand = rounded; cand >= std::max(1, rounded - 1); --cand) {
            const double err = c[k] - sign * cand * q[k];
            const int s = magnitude_bits(cand);
            const double dist = err * err;
            for (int j = k - 1; j >= 0; --j) {
                if (best[j] == kInf) continue;
                const int run = k - j - 1;
                const double bits = (run >> 4) * zrl_bits + code_bits(p, ((run & 15) << 4) | s) + s;
                const double cost = best[j] + (zd[k - 1] - zd[j]) + dist + p.lambda * bits;
                if (cost < best[k]) {
                    best[k] = cost;
                    prev[k] = j;
                    value[k] = sign * cand;
                }
            }
        }
    }
    // Close the block: the zeros after the last nonzero and the EOB code.
    int last = 0;
    double total = zd[63] + p.lambda * code_bits(p, 0x00);
    for (int k = 1; k < 64; ++k) {
        if (best[k] == kInf) continue;
        const double cost = best[k] + (zd[63] - zd[k]) + (k < 63 ? p.lambda * code_bits(p, 0x00) : 0);
        if (cost < total) {
            total = cost;
            last = k;
        }
    }
    for (int k = 1; k < 64; ++k) out[k] = 0;
    for (int k = last; k > 0; k = prev[k]) out[k] = static_cast<std::int16_t>(value[k]);
}

}  // namespace imgtool::codec::jpeg
