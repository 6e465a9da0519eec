// Internals of codec/jpeg/dct.hpp: the tests' reference transforms and the scalar paths that the
// SIMD dispatch falls back to (and that the tests compare the AVX2 paths with).
#pragma once

#include <cstddef>
#include <cstdint>

#include "codec/jpeg/dct.hpp"

namespace imgtool::codec::jpeg {

// The direct double-precision sums of T.81 §A.3.3 (O(64·64), for tests).
void fdct_reference(const double in[64], double out[64]);
void idct_reference(const double in[64], double out[64]);

// Separable (rows then columns), float, a precomputed 8×8 cosine matrix.
void fdct_float(const float in[64], float out[64]);
void idct_float(const float in[64], float out[64]);

// The scalar paths; fdct_islow, idct_islow_u8 and fdct_quantize use AVX2 versions
// (dct_avx2.cpp) when the CPU has AVX2 (__builtin_cpu_supports), with equal results for valid
// data (dequantized coefficients below 2^13 in magnitude; the tests compare them).
bool dct_has_avx2();
void fdct_islow_scalar(std::int32_t data[64]);
void idct_islow_u8_scalar(const std::int16_t coef[64], const std::uint16_t quant[64],
                          std::uint8_t* out, std::ptrdiff_t stride);
void fdct_quantize_scalar(const std::uint8_t* src, std::ptrdiff_t stride, const QuantDivisors& q,
                          std::int16_t out[64]);

}  // namespace imgtool::codec::jpeg
