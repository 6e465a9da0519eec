// Run-length coding of runs of identical elements, in two variants:
//
//  (a) the course's escape-symbol scheme ("escape, count, value") of the lossless-coding
//      lecture, made exact below: header, literal escapes, count offsets, element sizes;
//  (b) PackBits, Apple Computer, "Technical Note TN1023: Understanding PackBits" (1996), also
//      TIFF 6.0 (Adobe, 1992) section 9, compression = 32773.
//
// Both work on elements of `element_bytes` bytes (1..8): 1 for plain bytes, 2..8 for whole
// samples or pixels (3 for RGB8, 8 for RGBA16). A run is a sequence of identical elements.
// The input size must be a multiple of element_bytes.
//
// ---------------------------------------------------------------------------------------------
// (a) Escape format, for element size K (K = element_bytes):
//
//     stream  := ESC token*                    the first byte names the escape byte ESC
//     token   := L                             L != ESC: the literal byte L
//              | ESC 0x00                      one literal byte of value ESC
//              | ESC c e[1] ... e[K]           c in 1..255: the K-byte element e repeated
//                                              n = c + B - 1 times, B = 2 for K <= 2,
//                                              B = 1 for K >= 3 (so n in 2..256 or 1..255)
//
//   A run token starts at an element boundary of the output (the number of bytes decoded
//   before it is a multiple of K); its element bytes are raw (an ESC among them is not
//   escaped). Literal bytes may be grouped arbitrarily, but the decoded size must be a multiple
//   of K. There is no end marker: the stream ends with its last token (the container knows the
//   encoded size); the empty input encodes to the single header byte.
//
//   Encoder: ESC is the least frequent byte value of the data (ties: the smallest value).
//   A run of n elements, of which each contains e bytes equal to ESC, costs n·(K + e) bytes as
//   literals and 2 + K bytes as one token, so it is written as tokens exactly when
//   n·(K + e) > K + 2: for bytes, runs of >= 4, or >= 2 of ESC itself; for K = 2, runs of >= 3,
//   or >= 2 when the element contains ESC; for K >= 3, runs of >= 2, or even a single element
//   when it holds >= 3 ESC bytes. Runs longer than the count range (256 or 255
//   elements) are split into maximal tokens; a remainder too short for a token is written as
//   literals. The output is therefore never longer than the literal coding,
//   1 + size + (number of ESC bytes in the data), and at most 1 + 2·size.
//
// (b) PackBits format, for element size K:
//
//     stream  := packet*
//     packet  := h e[1] ... e[K·(h+1)]          h in 0..127: h+1 literal elements follow
//              | h e[1] ... e[K]                h in -127..-1 (the byte as int8): the element
//                                               repeated 1 - h times (2..128)
//              | 0x80                           h = -128: no operation (never written)
//
//   Encoder: runs of at least 3 elements for K = 1 (as Apple's: it reproduces TN1023's example
//   byte for byte), at least 2 for K >= 2, become repeat packets (split every 128 elements; a
//   remainder below the threshold joins the literals);
//   everything else becomes literal packets of up to 128 elements. The empty input encodes to
//   the empty stream; the output is at most size + ceil(size / (128·K)) bytes.
// ---------------------------------------------------------------------------------------------
//
// Misuse of the encoders (element_bytes outside 1..8, or data.size() not a multiple of it)
// returns an empty vector; no valid encoding of non-empty data is empty, and no valid escape
// encoding at all is.
//
// Decoders treat every byte as hostile: every read is bounds-checked, the output never exceeds
// max_output_bytes (limit_exceeded otherwise), and malformed input gives corrupt_data; errors
// carry Error::offset, the byte offset in `encoded` where the problem is (for truncation: the
// end of the input, "truncated at byte N"). Decoding runs in two passes over the input: one
// that validates and sizes, then one that fills an output allocated once at its exact size.
// A stream cut between two tokens is still well formed (a prefix of the data); callers that
// know the decoded size use the *_exact decoders, which reject any other size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "color/core/error.hpp"

namespace imgtool::codec {

inline constexpr std::size_t kRleMaxElementBytes = 8;

// Escape-symbol RLE; the escape byte is chosen as the least frequent byte of the data.
std::vector<std::uint8_t> rle_escape_encode(std::span<const std::uint8_t> data,
                                            std::size_t element_bytes);
// The same with a given escape byte (any value works; the least frequent one is best).
std::vector<std::uint8_t> rle_escape_encode(std::span<const std::uint8_t> data,
                                            std::size_t element_bytes, std::uint8_t escape);
// The least frequent byte value of the data (ties: the smallest value); what the encoder uses.
std::uint8_t rle_choose_escape(std::span<const std::uint8_t> data);

Result<std::vector<std::uint8_t>> rle_escape_decode(std::span<const std::uint8_t> encoded,
                                                    std::size_t element_bytes,
                                                    std::size_t max_output_bytes);
// Decodes and requires exactly expected_bytes of output (corrupt_data otherwise).
Result<std::vector<std::uint8_t>> rle_escape_decode_exact(std::span<const std::uint8_t> encoded,
                                                          std::size_t element_bytes,
                                                          std::size_t expected_bytes);

// PackBits generalised to elements of element_bytes bytes (element_bytes = 1 is the classic
// byte-oriented PackBits of TIFF and Apple).
std::vector<std::uint8_t> packbits_encode(std::span<const std::uint8_t> data,
                                          std::size_t element_bytes);
Result<std::vector<std::uint8_t>> packbits_decode(std::span<const std::uint8_t> encoded,
                                                  std::size_t element_bytes,
                                                  std::size_t max_output_bytes);
Result<std::vector<std::uint8_t>> packbits_decode_exact(std::span<const std::uint8_t> encoded,
                                                        std::size_t element_bytes,
                                                        std::size_t expected_bytes);

}  // namespace imgtool::codec
