// The `huffman4` byte-stream stage (stage id 7): canonical Huffman codes limited to 12 bits,
// one code per block as in `huffman` (codec/entropy/huffman.hpp), with block lengths chosen by
// the encoder (the `lossless` preset aligns them with the residual planes), and each block's
// symbols split into four contiguous quarters, each coded as its own byte-aligned bit stream.
// The decoder runs the four streams in one loop (four independent dependency chains instead of
// one) and reads them through a single-level 4096-entry table whose entries hold one or two
// symbols, so decoding has no second-level lookup and no per-symbol validity branch (a
// complete code leaves no 12-bit string undecodable).
//
// Encoded form (all bit streams MSB-first, as in codec/entropy/bit_io.hpp):
//
//     varint      n = number of bytes, LEB128 (low 7 bits first), as in `huffman`
//     varint      B = number of blocks (0 exactly when n = 0)
//     B varints   the block lengths, each 1..kHuffman4MaxBlockSize, summing to n
//     per block, in order:
//       code lengths   the block's 256 code lengths (write_code_lengths), each 0..12,
//                      zero-padded to a byte boundary
//       if the code has two or more symbols:
//         4 × u32 LE   L0..L3, the byte lengths of the four streams
//         stream k     L_k bytes: the codes of block bytes [k·m/4, (k+1)·m/4) (m = block
//                      length, integer division), zero-padded to a byte boundary
//       (a block of a single distinct byte value has no sizes and no streams)
//
// Decoding rules (all violations are corrupt_data "huffman4: ... at byte N", N an offset in
// the encoded span): code lengths must form a complete code (or a single symbol of length 1)
// with no length above 12; the stream sizes must fit in the input; each stream must decode to
// exactly its quarter, ending in its last byte (padding only in that byte); no bytes may follow
// the last block. The declared length must not exceed max_output_bytes (limit_exceeded), and
// output memory is reserved up front only up to 8 bytes per input byte plus one block (a
// complete code of two or more symbols spends at least one bit per symbol), then grows per block.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "color/core/error.hpp"

namespace imgtool::codec {

// Longest code of the huffman4 stage (the decoder's table is 2^12 entries).
inline constexpr int kHuffman4MaxCodeLength = 12;
// Longest block (2^24 bytes: its streams' sizes fit the u32 fields with room to spare).
inline constexpr std::size_t kHuffman4MaxBlockSize = std::size_t{1} << 24;

// Blocks of the given lengths (each clipped to kHuffman4MaxBlockSize and to what is left; zero
// lengths skipped), the rest of the data in blocks of kHuffmanBlockSize (256 KiB). Empty
// block_bytes: all blocks of 256 KiB. Deterministic: the same input gives the same bytes.
std::vector<std::uint8_t> huffman4_encode_bytes(std::span<const std::uint8_t> data,
                                                std::span<const std::size_t> block_bytes = {});

Result<std::vector<std::uint8_t>> huffman4_decode_bytes(std::span<const std::uint8_t> encoded,
                                                        std::size_t max_output_bytes);

}  // namespace imgtool::codec
