// Rate-distortion optimized quantization of one block's AC coefficients ("trellis
// quantization", as in mozjpeg's jcdctmgr.c, after Ramchandran and Vetterli, "Rate-distortion
// optimal fast thresholding with complete JPEG/MPEG decoder compatibility", IEEE TIP 1994).
//
// Minimises D + λ·R over the choice of quantized values, where D is the squared error in the
// DCT domain (the DCT is orthonormal, so it equals the block's pixel-domain squared error) and R
// the bits the Huffman code spends: for each nonzero coefficient its run/size symbol's code
// length plus the magnitude bits, a ZRL code per 16 zeros of a longer run, and the EOB code.
// Each coefficient may take its rounded value, the next value towards zero, or zero; a dynamic
// programme over "position of the last nonzero coefficient so far" finds the optimum exactly
// (O(63²) per block). The DC coefficient keeps its rounded value (it is coded differentially).
#pragma once

#include <array>
#include <cstdint>

namespace imgtool::codec::jpeg {

struct TrellisParams {
    std::array<std::uint8_t, 256> ac_length{};  // code length per AC symbol, 0 = no code
    double lambda = 0;                         // squared error units per bit
};

// fdct8: the block's fdct_islow output (natural order, 8× the coefficients); quant: natural
// order; out: quantized coefficients in zigzag order (out[0] = rounded DC).
void trellis_quantize(const std::int32_t fdct8[64], const std::uint16_t quant[64],
                      const TrellisParams& params, std::int16_t out[64]);

// λ for a quantization table: alpha · (mean AC step)² (squared-error units per bit).
double trellis_lambda(const std::uint16_t quant[64], double alpha);

}  // namespace imgtool::codec::jpeg
