// The 8×8 two-dimensional DCT-II of ITU-T T.81 §A.3.3 and its inverse:
//   F(u,v) = 1/4 C(u) C(v) Σx Σy f(x,y) cos((2x+1)uπ/16) cos((2y+1)vπ/16),  C(0) = 1/√2, else 1
//   f(x,y) = 1/4 Σu Σv C(u) C(v) F(u,v) cos((2x+1)uπ/16) cos((2y+1)vπ/16)
// - *_islow (this header): the factored integer transform of Loeffler, Ligtenberg and Moschytz (ICASSP 1989,
//   12 multiplies and 32 adds per 1-D transform) in 13-bit fixed point with 2 extra bits between
//   the passes — the arithmetic of the IJG "accurate integer" DCT (libjpeg jfdctint/jidctint),
//   so that the decoder's output equals libjpeg-turbo's `-dct int` bit for bit.
// The direct double-precision sums and a separable float version (the tests' references) and the
// scalar/AVX2 switches are in detail/dct_impl.hpp.
// Blocks are 64 values in natural (row-major) order: index = 8·y + x (y = row, v = vertical
// frequency).
#pragma once

#include <cstddef>
#include <cstdint>

namespace imgtool::codec::jpeg {

// Forward: `data` holds level-shifted samples (−128..127) and receives the coefficients scaled
// up by 8 (as libjpeg's jpeg_fdct_islow; quantize with divisor 8·Q).
void fdct_islow(std::int32_t data[64]);

// Inverse: out[i] = round(f) of the dequantized block coef[i]·quant[i], no level shift, no
// clamping (the IEEE 1180 form).
void idct_islow(const std::int16_t coef[64], const std::uint16_t quant[64], std::int32_t out[64]);

// Inverse for decoding: dequantize, transform, add 128 and clamp to 0..255; row r of the block
// goes to out + r·stride.
void idct_islow_u8(const std::int16_t coef[64], const std::uint16_t quant[64], std::uint8_t* out,
                   std::ptrdiff_t stride);

// idct_islow_u8 of `blocks` horizontally adjacent blocks (coefficients at coef + 64·b, output at
// out + 8·b); the AVX2 path transforms pairs of blocks in 16-bit lanes when their dequantized
// coefficients are small enough for it to be exact (dct_avx2.cpp), else block by block (same
// results).
void idct_islow_u8_row(const std::int16_t* coef, const std::uint16_t quant[64], std::uint8_t* out,
                       std::ptrdiff_t stride, int blocks);
// The same, leaving the blocks all zero afterwards (the streaming decoder's row of blocks is
// then ready for the next MCU row without a separate fill pass).
void idct_islow_u8_row_clear(std::int16_t* coef, const std::uint16_t quant[64], std::uint8_t* out,
                             std::ptrdiff_t stride, int blocks);

// Quantization divisors for fdct_quantize: d = 8·Q (the FDCT output is 8× the coefficient),
// |q| = (|v| + d/2) / d computed as ((|v| + d/2) · m) >> 32 with m = ceil(2^32 / d), which is
// exact for |v| + d/2 < 2^32 / d (always so for 8-bit samples). Natural order.
//
// The SIMD path also has a 16-bit form (Granlund and Montgomery, "Division by invariant integers
// using multiplication", PLDI 1994, Theorem 4.2 with N = 15): for a = |v| + d/2 < 2^15,
// l = ceil(log2 d) and m = floor(2^(15+l) / d) + 1 (< 2^16), floor(a / d) = (a·m) >> (15 + l),
// taken as two high-half multiplies, ((a·m) >> 16) · 2^(17−l) >> 16. It holds for every block of
// 8-bit samples (|v| ≤ 8·1024) when every d ≤ 16384 (fits16); other tables use the 32-bit form.
struct QuantDivisors {
    std::uint32_t half[64];
    std::uint32_t recip[64];
    alignas(32) std::uint16_t half16[64];
    alignas(32) std::uint16_t recip16[64];
    alignas(32) std::uint16_t scale16[64];
    bool fits16 = true;
    explicit QuantDivisors(const std::uint16_t quant[64]);
};

// Encoder block stage: level shift of the 8×8 samples at src (row stride `stride`), fdct_islow,
// quantization with rounding to nearest (libjpeg jcdctmgr.c); coefficients in natural order.
void fdct_quantize(const std::uint8_t* src, std::ptrdiff_t stride, const QuantDivisors& q,
                   std::int16_t out[64]);
// fdct_quantize of `blocks` horizontally adjacent blocks (block b at src + 8·b, its coefficients
// at out + 64·b); the AVX2 path transforms two blocks per pass (same results).
void fdct_quantize_row(const std::uint8_t* src, std::ptrdiff_t stride, int blocks,
                       const QuantDivisors& q, std::int16_t* out);

}  // namespace imgtool::codec::jpeg
