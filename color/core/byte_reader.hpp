// A bounds-checked little/big-endian reader over untrusted bytes: every read either succeeds or
// leaves a sticky failure that records the offset where the data ran out. Parsers check once
// per field group and report "truncated at byte N" (cf. wuffs, stb: hostile-input habits).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "color/core/error.hpp"

namespace imgtool {

class ByteReader {
public:
    explicit ByteReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

    std::size_t offset() const { return pos_; }
    std::size_t remaining() const { return failed_ ? 0 : bytes_.size() - pos_; }
    bool failed() const { return failed_; }

    std::uint8_t u8() { return std::uint8_t(take(1)); }
    std::uint16_t u16le() { return std::uint16_t(take(2)); }
    std::uint32_t u32le() { return std::uint32_t(take(4)); }
    std::uint64_t u64le() { return take(8); }
    std::uint16_t u16be() {
        std::uint16_t v = u16le();
        return std::uint16_t((v >> 8) | (v << 8));
    }

    // The next n bytes as a span (empty and failed when fewer remain).
    std::span<const std::uint8_t> bytes(std::size_t n) {
        if (failed_ || n > bytes_.size() - pos_) {
            fail();
            return {};
        }
        auto s = bytes_.subspan(pos_, n);
        pos_ += n;
        return s;
    }
    void skip(std::size_t n) { (void)bytes(n); }

    // corrupt_data "<what>: truncated at byte N" when a read ran out, else success.
    Status check(const std::string& what) const {
        if (!failed_) return {};
        Error e = make_error(ErrorKind::corrupt_data,
                             what + ": truncated at byte " + std::to_string(bytes_.size()));
        e.offset = bytes_.size();
        return e;
    }

private:
    std::uint64_t take(int n) {
        if (failed_ || std::size_t(n) > bytes_.size() - pos_) {
            fail();
            return 0;
        }
        std::uint64_t v = 0;
        for (int i = 0; i < n; ++i) v |= std::uint64_t(bytes_[pos_ + i]) << (8 * i);
        pos_ += std::size_t(n);
        return v;
    }
    void fail() {
        failed_ = true;
        pos_ = bytes_.size();
    }

    std::span<const std::uint8_t> bytes_;
    std::size_t pos_ = 0;
    bool failed_ = false;
};

}  // namespace imgtool
