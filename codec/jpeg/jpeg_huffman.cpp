// JPEG Huffman tables; see jpeg_huffman.hpp.
#include "codec/jpeg/detail/jpeg_huffman.hpp"

#include <algorithm>
#include <numeric>

#include "codec/entropy/huffman.hpp"

namespace imgtool::codec::jpeg {

HuffmanTable HuffmanTable::from_spec(const HuffmanSpec& spec) {
    HuffmanTable t;
    t.bits = spec.bits;
    t.values.assign(spec.values.begin(), spec.values.end());
    return t;
}

Status HuffmanTable::validate() const {
    const int total = std::accumulate(bits.begin(), bits.end(), 0);
    if (total > 256 || static_cast<std::size_t>(total) != values.size()) {
        return make_error(ErrorKind::corrupt_data, "jpeg: Huffman table has " +
                                                       std::to_string(total) + " codes");
    }
    // Annex C.2 code generation: consecutive codes per length, shifted left between lengths.
    std::uint32_t code = 0;
    for (int l = 0; l < 16; ++l) {
        code += bits[l];
        if (code > (1u << (l + 1))) {
            return make_error(ErrorKind::corrupt_data, "jpeg: Huffman table is over-subscribed");
        }
        code <<= 1;
    }
    return Status::success();
}

Result<HuffmanEncodeTable> make_encode_table(const HuffmanTable& table) {
    if (Status st = table.validate(); !st) return st.error();
    HuffmanEncodeTable e;
    std::uint32_t code = 0;
    std::size_t k = 0;
    for (int l = 1; l <= 16; ++l) {
        for (int i = 0; i < table.bits[l - 1]; ++i, ++k, ++code) {
            e.code[table.values[k]] = static_cast<std::uint16_t>(code);
            e.length[table.values[k]] = static_cast<std::uint8_t>(l);
        }
        code <<= 1;
    }
    return e;
}

HuffmanTable optimal_table(std::span<const std::uint64_t, 256> counts) {
    std::vector<std::uint64_t> freq(counts.begin(), counts.end());
    freq.push_back(1);  // dummy symbol 256: reserves the all-ones code
    std::vector<std::uint8_t> len = huffman_code_lengths(freq, 16);
    // The dummy must hold a longest code, and be last among them (HUFFVAL is sorted by
    // (length, symbol)), so that it gets the all-ones code. Swapping it with a longest-code
    // symbol never costs bits: that symbol's count is >= 1.
    const auto longest = std::max_element(len.begin(), len.end());
    if (*longest != len[256]) std::swap(*longest, len[256]);
    HuffmanTable t;
    for (int l = 1; l <= 16; ++l) {
        for (int s = 0; s < 256; ++s) {
            if (len[s] == l) {
                t.values.push_back(static_cast<std::uint8_t>(s));
                ++t.bits[l - 1];
            }
        }
    }
    if (t.values.empty()) {
        t.values.push_back(0);
        t.bits[0] = 1;
    }
    return t;
}

Result<HuffmanDecodeTable> HuffmanDecodeTable::build(const HuffmanTable& table) {
    if (Status st = table.validate(); !st) return st.error();
    HuffmanDecodeTable d;
    d.count_ = static_cast<int>(table.values.size());
    std::copy(table.values.begin(), table.values.end(), d.values_.begin());
    // F.2.2.3 decoder tables and the lookahead table for codes of up to kLookBits bits.
    std::int32_t code = 0;
    int k = 0;
    d.maxcode_.fill(-1);
    for (int l = 1; l <= 16; ++l) {
        const int n = table.bits[l - 1];
        d.valoffset_[l] = k - code;
        for (int i = 0; i < n; ++i, ++k, ++code) {
            if (l <= kLookBits) {
                const int shift = kLookBits - l;
                const int rs = table.values[k], run = rs >> 4, size = rs & 15;
                for (int j = 0; j < (1 << shift); ++j) {
                    const int idx = (code << shift) | j;
                    d.look_[idx] = static_cast<std::uint16_t>(l << 8 | rs);
                    if (size == 0 && run == 0) {
                        d.ac_fast_[idx] = 0xFF00u | std::uint32_t(l);  // EOB
                    } else if (size != 0 && l + size <= kLookBits) {
                        const auto bits = std::uint32_t(j >> (shift - size));
                        const int value = extend(bits, size);
                        d.ac_fast_[idx] = std::uint32_t(std::uint16_t(value)) << 16 |
                                          std::uint32_t(run) << 8 | std::uint32_t(l + size);
                    }
                }
            }
        }
        if (n > 0) d.maxcode_[l] = code - 1;
        code <<= 1;
    }
    return d;
}

int HuffmanDecodeTable::decode_slow(BitReader& r, std::uint32_t bits16) const {
    for (int l = kLookBits + 1; l <= 16; ++l) {
        const std::int32_t code = static_cast<std::int32_t>(bits16 >> (16 - l));
        if (code <= maxcode_[l]) {
            const std::int32_t idx = code + valoffset_[l];
            if (idx < 0 || idx >= count_) return -1;
            r.skip_fast(l);
            return values_[idx];
        }
    }
    return -1;
}

}  // namespace imgtool::codec::jpeg
