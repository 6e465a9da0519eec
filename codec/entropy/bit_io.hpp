// Bit-level I/O for the entropy coders: a buffered MSB-first BitWriter and a BitReader with a
// 64-bit refill buffer that never reads out of bounds.
//
// Bit order: MSB-first. The first bit written is bit 7 of byte 0, and a value put with
// put(v, n) appears with its most significant bit first (as in JPEG, unlike DEFLATE's LSB-first
// packing), so a canonical Huffman code can be written as one integer.
//
// Reading past the end: BitReader supplies zero bits once the input is exhausted and records the
// fact; overrun() becomes true as soon as a consumed bit lies beyond the input, and stays true.
// A decoder can therefore run a whole block without per-bit bounds checks and call
// check("what") once at the end, which gives a corrupt-data error "what: truncated at byte N"
// (N = size of the input). Peeking past the end is not an overrun, only consuming is.
//
// Hot paths (put, peek, skip, get) are inline here; refill and flush of full buffers are inline
// too, growth of the output buffer and the byte-by-byte tail refill live in bit_io.cpp.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "color/core/error.hpp"

namespace imgtool::codec {

namespace detail {

inline std::uint64_t load_be64(const std::uint8_t* p) {
    std::uint64_t v;
    std::memcpy(&v, p, sizeof v);
    if constexpr (std::endian::native == std::endian::little) v = __builtin_bswap64(v);
    return v;
}

inline void store_be64(std::uint8_t* p, std::uint64_t v) {
    if constexpr (std::endian::native == std::endian::little) v = __builtin_bswap64(v);
    std::memcpy(p, &v, sizeof v);
}

}  // namespace detail

// Appends bits MSB-first to a growing byte buffer. Bits are gathered in a 64-bit accumulator and
// stored eight bytes at a time.
class BitWriter {
public:
    BitWriter() = default;

    // Appends the low `count` bits of `bits`, most significant first; bits above `count` are
    // ignored. count is 0..64 (up to 57 takes the single-store fast path).
    void put(std::uint64_t bits, int count) {
        if (count <= 0) return;
        if (count > 57) [[unlikely]] {
            put_wide(bits, count);
            return;
        }
        bits &= (std::uint64_t{1} << count) - 1;
        if (used_ + count > 64) flush_whole_bytes();
        // used_ + count <= 64 and count >= 1, so the shift is 0..63.
        acc_ |= bits << (64 - used_ - count);
        used_ += count;
    }

    // Pads with zero bits up to the next byte boundary (nothing if already aligned).
    void align() { used_ = (used_ + 7) & ~7; }

    // Number of bits written so far (including padding from align()).
    std::size_t bit_count() const { return pos_ * 8 + static_cast<std::size_t>(used_); }

    // Pads to a byte boundary and returns the bytes; the writer is empty afterwards.
    std::vector<std::uint8_t> finish();

private:
    void put_wide(std::uint64_t bits, int count);
    void grow();

    // Moves the whole bytes of the accumulator into the buffer; leaves used_ < 8.
    void flush_whole_bytes() {
        if (buf_.size() < pos_ + 8) grow();
        detail::store_be64(buf_.data() + pos_, acc_);
        const int bytes = used_ >> 3;
        pos_ += static_cast<std::size_t>(bytes);
        acc_ = bytes == 8 ? 0 : acc_ << (bytes * 8);
        used_ &= 7;
    }

    std::vector<std::uint8_t> buf_;  // bytes [0, pos_) are final; the rest is scratch
    std::size_t pos_ = 0;
    std::uint64_t acc_ = 0;  // pending bits, left-aligned: bit 63 is the oldest
    int used_ = 0;           // number of pending bits in acc_, 0..64
};

// Reads bits MSB-first from a byte span. Keeps 56..64 bits buffered; loads eight bytes at a time
// while at least eight remain and byte by byte (then zeros) near the end.
class BitReader {
public:
    explicit BitReader(std::span<const std::uint8_t> data)
        : data_(data.data()), size_(data.size()) {}

    // The next `count` bits (0..32) as an integer, without consuming them.
    std::uint32_t peek(int count) {
        if (avail_ < count) refill();
        // Two shifts so that count == 0 gives 0 without an undefined 64-bit shift.
        return static_cast<std::uint32_t>((buf_ >> 1) >> (63 - count));
    }

    // Consumes `count` bits (0..56).
    void skip(int count) {
        if (avail_ < count) refill();
        buf_ <<= count;
        avail_ -= count;
    }

    // Reads and consumes `count` bits (0..32).
    std::uint32_t get(int count) {
        const std::uint32_t v = peek(count);
        skip(count);
        return v;
    }

    // Skips to the next byte boundary of the input.
    void align() { skip(avail_ & 7); }

    // Makes at least 56 bits available to peek_fast / skip_fast (zeros past the end).
    void refill() {
        if (pos_ + 8 <= size_) [[likely]] {
            // Branch-free refill: OR in the next eight bytes; the bytes beyond the whole ones now
            // claimed are re-read next time, and OR-ing the same bits again changes nothing.
            buf_ |= detail::load_be64(data_ + pos_) >> avail_;
            pos_ += static_cast<std::size_t>((63 - avail_) >> 3);
            avail_ |= 56;
        } else {
            refill_tail();
        }
    }

    // peek / skip without the refill check: the caller has called refill() and consumed at most
    // 56 bits since then; peek_fast takes count 1..32 (one shift, no count == 0 case).
    std::uint32_t peek_fast(int count) const {
        return static_cast<std::uint32_t>(buf_ >> (64 - count));
    }
    void skip_fast(int count) {
        buf_ <<= count;
        avail_ -= count;
    }

    // Bits consumed so far.
    std::size_t bit_position() const { return pos_ * 8 - static_cast<std::size_t>(avail_); }
    // Bytes consumed so far, a partly consumed byte counting as consumed (ceil(bits / 8)). Equals
    // the offset of the next byte after align(); exceeds size() only after an overrun.
    std::size_t byte_position() const { return (bit_position() + 7) / 8; }
    std::size_t size() const { return size_; }

    // True once a bit beyond the end of the input has been consumed (sticky).
    bool overrun() const { return bit_position() > size_ * 8; }

    // corrupt-data "<what>: truncated at byte N" (N = size()) after an overrun; success
    // otherwise. Error::offset is not set: N counts bytes of this span, not of a file.
    Status check(const char* what) const {
        if (!overrun()) [[likely]] return Status::success();
        return truncated_error(what);
    }

private:
    void refill_tail();
    Error truncated_error(const char* what) const;

    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;     // bytes claimed by the buffer; past size_ counts virtual zero bytes
    std::uint64_t buf_ = 0;   // left-aligned; bits below avail_ are the next stream bits or zero
    int avail_ = 0;           // valid bits in buf_
};

}  // namespace imgtool::codec
