// Huffman coding building blocks: optimal length-limited code lengths by package-merge
// (Larmore and Hirschberg, "A fast algorithm for optimal length-limited Huffman codes", JACM
// 1990), canonical code assignment as in RFC 1951 §3.2.2, an encoder table, a two-level
// table-driven decoder, a compact (DEFLATE-like, run-length coded) serialization of code
// lengths, and a byte-stream stage (huffman_encode_bytes / huffman_decode_bytes) for codec
// chains. Bits are MSB-first (codec/entropy/bit_io.hpp), so a code is written as one integer.
//
// Which length sets are valid (check_code_lengths, both from_lengths): every length is 0..15
// (0 = unused symbol), the Kraft sum Σ 2^-len is at most 1 (else "over-subscribed"), and the
// code is complete (Kraft sum exactly 1) — except for two degenerate cases that are allowed:
// no used symbol at all (every bit string is an invalid code) and exactly one used symbol, which
// must have length 1 (code "0"; "1" is invalid). Decoding an unassigned code returns -1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/entropy/bit_io.hpp"
#include "color/core/error.hpp"

namespace imgtool::codec {

// Longest code length that codes, decoders and the serialized form carry.
inline constexpr int kMaxCodeLength = 15;
// Largest alphabet a HuffmanDecoder / read_code_lengths accepts (symbols fit in 24 bits).
inline constexpr std::size_t kMaxAlphabetSize = std::size_t{1} << 24;

// Optimal code lengths for the given symbol frequencies with no length above max_len, by
// package-merge in O(n · max_len) time after an O(n log n) sort (n = symbols with freq > 0).
// Symbols with freq 0 get length 0; a single used symbol gets length 1; no used symbol gives all
// zeros. Lengths are optimal: Σ freq·len is minimal among prefix codes with lengths ≤ max_len, so
// they equal an unlimited Huffman code's cost whenever the limit does not bind.
// Edge rules: max_len < 1 is treated as 1; if more than 2^max_len symbols are used, the limit is
// raised to ceil(log2(used)) (such lengths above 15 are not accepted by the coders here). If the
// frequencies sum beyond 2^63 / max_len they are scaled down (keeping every used symbol ≥ 1)
// so that no sum overflows; the result is then optimal for the scaled frequencies.
std::vector<std::uint8_t> huffman_code_lengths(std::span<const std::uint64_t> freqs,
                                               int max_len = kMaxCodeLength);

// Success when `lengths` is a valid length set (see the top of this file); corrupt-data otherwise.
Status check_code_lengths(std::span<const std::uint8_t> lengths);

// Canonical codes (RFC 1951 §3.2.2): shorter codes first, equal lengths in symbol order, codes of
// one length consecutive. codes[s] holds the lengths[s]-bit code of symbol s (MSB = first bit),
// 0 for unused symbols. Lengths may be 0..32; for a set with Kraft sum ≤ 1 the result is a prefix
// code (for other sets the values are defined but not a prefix code).
std::vector<std::uint32_t> canonical_codes(std::span<const std::uint8_t> lengths);

// Encoder table: code and length per symbol.
class HuffmanEncoder {
public:
    // invalid-argument when check_code_lengths fails.
    static Result<HuffmanEncoder> from_lengths(std::span<const std::uint8_t> lengths);

    // Writes the code of `symbol` (which must have a nonzero length; one of length 0 writes
    // nothing).
    void put(BitWriter& w, std::size_t symbol) const {
        const std::uint32_t e = table_[symbol];
        w.put(e >> 8, static_cast<int>(e & 0xFF));
    }
    std::uint32_t code(std::size_t symbol) const { return table_[symbol] >> 8; }
    int length(std::size_t symbol) const { return static_cast<int>(table_[symbol] & 0xFF); }
    std::size_t size() const { return table_.size(); }
    // Packed entries, code << 8 | length, for callers that batch several codes per put().
    std::span<const std::uint32_t> table() const { return table_; }

private:
    std::vector<std::uint32_t> table_;
};

// Table-driven canonical Huffman decoder. A root table indexed by the next root_bits() bits
// (min(10, longest code), at least 1) gives symbol and length of every code that fits; a code
// prefix of a longer code points to a second-level table indexed by the following bits (at most
// 15 - 10 = 5 more). Each decode is one or two lookups, never a bit-by-bit walk.
class HuffmanDecoder {
public:
    static constexpr int kRootBits = 10;

    // corrupt-data when check_code_lengths fails; limit-exceeded beyond kMaxAlphabetSize symbols.
    static Result<HuffmanDecoder> from_lengths(std::span<const std::uint8_t> lengths);

    // The next symbol, or -1 for a bit string that is no code (nothing is consumed then).
    int decode(BitReader& r) const {
        std::uint32_t e = table_[r.peek(root_bits_)];
        std::uint32_t len = e & 0xFF;
        if (len & kLink) [[unlikely]] {
            r.skip(root_bits_);
            e = table_[(e >> 8) + r.peek(static_cast<int>(len & 0x7F))];
            len = e & 0xFF;
        }
        if (len == 0) [[unlikely]] return -1;
        r.skip(static_cast<int>(len));
        return static_cast<int>(e >> 8);
    }

    // As decode, without refill checks: the caller has called r.refill() and consumed at most
    // 56 - 15 bits since, so three decode_fast calls fit between refills.
    int decode_fast(BitReader& r) const {
        std::uint32_t e = table_[r.peek_fast(root_bits_)];
        std::uint32_t len = e & 0xFF;
        if (len & kLink) [[unlikely]] {
            r.skip_fast(root_bits_);
            e = table_[(e >> 8) + r.peek_fast(static_cast<int>(len & 0x7F))];
            len = e & 0xFF;
        }
        if (len == 0) [[unlikely]] return -1;
        r.skip_fast(static_cast<int>(len));
        return static_cast<int>(e >> 8);
    }

    int root_bits() const { return root_bits_; }
    int max_length() const { return max_length_; }
    // Number of symbols with a code (0, 1 or ≥ 2).
    std::size_t used_symbols() const { return used_; }
    // The symbol of a single-symbol code, -1 otherwise.
    int only_symbol() const { return only_symbol_; }

private:
    static constexpr std::uint32_t kLink = 0x80;
    // Entry: value << 8 | tag. tag 0 = invalid code; 1..15 = a symbol (value) and the bits it
    // consumes from this level; kLink | n = value is the offset of an n-bit second-level table.
    std::vector<std::uint32_t> table_;
    int root_bits_ = 1;
    int max_length_ = 0;
    std::size_t used_ = 0;
    int only_symbol_ = -1;
};

// Writes `lengths` (each 0..15) compactly: DEFLATE-style run-length symbols (0..15 literal
// lengths; 16 = repeat the previous length 3..6 times; 17 / 18 = 3..10 / 11..138 zeros; 19 =
// 139..65674 zeros, 16 extra bits) coded with their own canonical code, whose lengths (≤ 7) are
// sent first as 3-bit fields in the order 16 17 18 19 0 8 7 9 6 10 5 11 4 12 3 13 2 14 1 15,
// trailing zeros omitted (5-bit count - 4). The alphabet size is not written; the reader must
// know it. A sparse 65536-symbol alphabet costs a few bytes per used symbol.
void write_code_lengths(BitWriter& w, std::span<const std::uint8_t> lengths);

// Reads what write_code_lengths wrote for an alphabet of alphabet_size symbols. corrupt-data for
// a bad or truncated header ("code lengths: truncated at byte N"), a repeat with no previous
// length or a run past the alphabet's end; limit-exceeded beyond kMaxAlphabetSize. The lengths
// are not checked for being a valid code (HuffmanDecoder::from_lengths does that).
Result<std::vector<std::uint8_t>> read_code_lengths(BitReader& r, std::size_t alphabet_size);

// Byte-stream stage. Blocks of this many input bytes each get their own code.
inline constexpr std::size_t kHuffmanBlockSize = std::size_t{256} * 1024;

// Encoded form: the input length as an LEB128 varint (bytes, low 7 bits first), then a bit
// stream (MSB-first, zero-padded to a byte) of one block per kHuffmanBlockSize input bytes (the
// last one shorter): the block's 256 code lengths (write_code_lengths) and its bytes' codes. A
// block of a single distinct byte value carries no codes (the length alone says how many).
// Empty input encodes to the single byte 0.
std::vector<std::uint8_t> huffman_encode_bytes(std::span<const std::uint8_t> data);

// Decodes huffman_encode_bytes' output. Errors: limit-exceeded when the declared length exceeds
// max_output_bytes (checked before allocating); corrupt-data "huffman: truncated at byte N" for
// truncated input, "huffman: invalid code at byte N" for a bit string that is no code, bad code
// length sets, an overlong varint, or bytes after the end of the stream. Never reads out of
// bounds; output memory grows by block, up to the declared length.
Result<std::vector<std::uint8_t>> huffman_decode_bytes(std::span<const std::uint8_t> encoded,
                                                       std::size_t max_output_bytes);

}  // namespace imgtool::codec
