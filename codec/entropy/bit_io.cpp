// Out-of-line parts of the MSB-first BitWriter / BitReader: buffer growth, wide puts, the
// byte-by-byte refill near the end of the input and the truncation error.
#include "codec/entropy/bit_io.hpp"

#include <algorithm>
#include <string>
#include <utility>

namespace imgtool::codec {

void BitWriter::put_wide(std::uint64_t bits, int count) {
    // count is 58..64: the high part first (MSB-first), then the low 32 bits.
    put(bits >> 32, count - 32);
    put(bits & 0xFFFFFFFFu, 32);
}

void BitWriter::grow() {
    const std::size_t need = pos_ + 8;
    buf_.resize(std::max({need, buf_.size() * 2, std::size_t{256}}));
}

std::vector<std::uint8_t> BitWriter::finish() {
    align();
    flush_whole_bytes();  // used_ is a multiple of 8, so this empties the accumulator
    buf_.resize(pos_);
    std::vector<std::uint8_t> out = std::move(buf_);
    buf_.clear();
    pos_ = 0;
    acc_ = 0;
    used_ = 0;
    return out;
}

void BitReader::refill_tail() {
    // Fewer than eight bytes left: take them one by one, then virtual zero bytes (pos_ keeps
    // counting them, which is what makes overrun() and bit_position() exact).
    while (avail_ <= 56) {
        const std::uint64_t byte = pos_ < size_ ? data_[pos_] : 0;
        buf_ |= byte << (56 - avail_);
        ++pos_;
        avail_ += 8;
    }
}

Error BitReader::truncated_error(const char* what) const {
    // The offset stays in the message only: it counts bytes of this reader's span, which may be a
    // part of a file, so Error::offset (an offset in the file) is left to the caller.
    return make_error(ErrorKind::corrupt_data,
                      std::string(what) + ": truncated at byte " + std::to_string(size_));
}

}  // namespace imgtool::codec
