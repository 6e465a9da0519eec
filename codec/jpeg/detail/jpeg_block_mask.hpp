// Internal to the JPEG codec: which coefficients of a block are nonzero, as a 64-bit mask in
// zigzag order (bit k = coefficient k of the zigzag sequence, T.81 Figure A.6), from a block in
// natural order. Used by the encoder's Huffman coder and the decoder's refinement scans.
#pragma once

#include <cstddef>
#include <cstdint>

namespace imgtool::codec::jpeg {

// SSSE3 byte shuffles when the CPU has them (runtime detection), else the scalar loop.
std::uint64_t zigzag_nonzero_mask(const std::int16_t* natural);
std::uint64_t zigzag_nonzero_mask_scalar(const std::int16_t* natural);

// The number of set bits of n masks (the nonzero coefficients of n blocks): the POPCNT
// instruction when the CPU has it (runtime detection; the baseline x86-64 target has none and
// __builtin_popcountll would call libgcc per mask), else the same builtin.
std::uint64_t count_bits(const std::uint64_t* masks, std::size_t n);

}  // namespace imgtool::codec::jpeg
