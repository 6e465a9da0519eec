// The `huffman4` stage: 12-bit-limited canonical Huffman codes (package-merge, huffman.hpp),
// four byte-aligned streams per block decoded in one interleaved loop through a single-level
// table of one or two symbols per entry. Format and decoding rules: codec/entropy/huffman4.hpp.
#include "codec/entropy/huffman4.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

#include "codec/entropy/bit_io.hpp"
#include "codec/entropy/huffman.hpp"

namespace imgtool::codec {

namespace {

constexpr int kBits = kHuffman4MaxCodeLength;
constexpr std::size_t kTableSize = std::size_t{1} << kBits;
constexpr int kStreams = 4;

// Quarter k of a block of m symbols: [k·m/4, (k+1)·m/4).
constexpr std::size_t quarter_start(std::size_t m, int k) { return std::size_t(k) * m / kStreams; }

void put_u32le(std::uint8_t* p, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = std::uint8_t(v >> (8 * i));
}
std::uint32_t get_u32le(const std::uint8_t* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
           std::uint32_t(p[3]) << 24;
}

// MSB-first writer into a buffer with at least 8 bytes of slack after the last whole byte it
// will write. The pending bits are the low `used` bits of acc (bits above are stale and shifted
// out on store); used < 8 between groups, and a group adds at most 48 bits.
struct GroupWriter {
    std::uint8_t* p;
    std::uint8_t* begin;
    std::uint64_t acc = 0;
    int used = 0;

    void put(std::uint64_t bits, int count) {
        acc = (acc << count) | bits;
        used += count;
        detail::store_be64(p, acc << (64 - used));  // count >= 1, so used >= 1
        p += used >> 3;
        used &= 7;
    }
    std::size_t finish() {
        if (used > 0) {
            detail::store_be64(p, acc << (64 - used));
            ++p;
            used = 0;
        }
        return std::size_t(p - begin);
    }
};

// Codes of symbols [i, end) into a buffer at p (with the slack GroupWriter needs), four per
// store (4 · 12 = 48 bits); returns the bytes written. The writer lives in locals so that its
// state stays in registers.
std::size_t put_codes(std::uint8_t* begin, const std::uint32_t* t, const std::uint8_t* s,
                      std::size_t i, std::size_t end) {
    GroupWriter w{begin, begin};
    std::uint8_t* p = begin;
    std::uint64_t acc = 0;
    int used = 0;
    for (; i + 4 <= end; i += 4) {
        const std::uint32_t a = t[s[i]], b = t[s[i + 1]], c = t[s[i + 2]], d = t[s[i + 3]];
        const int lb = int(b & 0xFF), lc = int(c & 0xFF), ld = int(d & 0xFF);
        const std::uint64_t bits = (std::uint64_t{a >> 8} << (lb + lc + ld)) |
                                   (std::uint64_t{b >> 8} << (lc + ld)) |
                                   (std::uint64_t{c >> 8} << ld) | (d >> 8);
        const int count = int(a & 0xFF) + lb + lc + ld;
        acc = (acc << count) | bits;
        used += count;
        detail::store_be64(p, acc << (64 - used));  // count >= 4, so used >= 1
        p += used >> 3;
        used &= 7;
    }
    w.p = p;
    w.acc = acc;
    w.used = used;
    for (; i < end; ++i) w.put(t[s[i]] >> 8, int(t[s[i]] & 0xFF));
    return w.finish();
}

void encode_block(std::vector<std::uint8_t>& out, std::span<const std::uint8_t> block,
                  std::array<std::vector<std::uint8_t>, kStreams>& scratch) {
    std::array<std::array<std::uint32_t, 256>, 4> part{};
    const std::size_t m = block.size();
    const std::uint8_t* s = block.data();
    const std::size_t m4 = m / 4 * 4;
    for (std::size_t i = 0; i < m4; i += 4) {
        ++part[0][s[i]];
        ++part[1][s[i + 1]];
        ++part[2][s[i + 2]];
        ++part[3][s[i + 3]];
    }
    for (std::size_t i = m4; i < m; ++i) ++part[0][s[i]];
    std::array<std::uint64_t, 256> freq{};
    for (std::size_t v = 0; v < 256; ++v) {
        freq[v] = std::uint64_t{part[0][v]} + part[1][v] + part[2][v] + part[3][v];
    }
    const std::vector<std::uint8_t> lengths = huffman_code_lengths(freq, kBits);
    BitWriter header;
    write_code_lengths(header, lengths);
    const std::vector<std::uint8_t> head = header.finish();
    out.insert(out.end(), head.begin(), head.end());
    std::size_t used = 0;
    for (std::uint8_t len : lengths) used += len != 0;
    if (used <= 1) return;

    const std::vector<std::uint32_t> codes = canonical_codes(lengths);
    std::array<std::uint32_t, 256> t{};
    for (std::size_t v = 0; v < 256; ++v) t[v] = codes[v] << 8 | lengths[v];

    std::array<std::size_t, kStreams> size{};
    for (int k = 0; k < kStreams; ++k) {
        const std::size_t first = quarter_start(m, k), last = quarter_start(m, k + 1);
        const std::size_t bound = (last - first) * kBits / 8 + 16;
        if (scratch[k].size() < bound) scratch[k].resize(bound);
        size[k] = put_codes(scratch[k].data(), t.data(), s, first, last);
    }
    const std::size_t at = out.size();
    out.resize(at + 4 * kStreams);
    for (int k = 0; k < kStreams; ++k) put_u32le(out.data() + at + 4 * k, std::uint32_t(size[k]));
    for (int k = 0; k < kStreams; ++k) {
        out.insert(out.end(), scratch[k].data(), scratch[k].data() + size[k]);
    }
}

[[gnu::cold]] Error corrupt(std::string message, std::size_t at) {
    Error e = make_error(ErrorKind::corrupt_data,
                         "huffman4: " + std::move(message) + " at byte " + std::to_string(at));
    e.offset = at;
    return e;
}

// Decoding tables of one complete code with lengths 1..12. single[i]: symbol | length << 8 of
// the code the 12 bits i start with. pair[i]: s0 | s1 << 8 | bits << 16 | count << 24, two
// symbols when both codes fit in the 12 bits, else one (s1 = 0).
struct Tables {
    std::array<std::uint16_t, kTableSize> single;
    std::array<std::uint32_t, kTableSize> pair;
};

void build_tables(std::span<const std::uint8_t> lengths, Tables& tb) {
    const std::vector<std::uint32_t> codes = canonical_codes(lengths);
    for (std::size_t v = 0; v < lengths.size(); ++v) {
        const int len = lengths[v];
        if (len == 0) continue;
        const std::size_t first = std::size_t{codes[v]} << (kBits - len);
        std::fill_n(tb.single.begin() + std::ptrdiff_t(first), std::size_t{1} << (kBits - len),
                    std::uint16_t(v | std::size_t(len) << 8));
    }
    for (std::size_t i = 0; i < kTableSize; ++i) {
        const std::uint32_t e0 = tb.single[i], l0 = e0 >> 8;
        const std::uint32_t e1 = tb.single[(i << l0) & (kTableSize - 1)], l1 = e1 >> 8;
        if (l0 + l1 <= std::uint32_t(kBits)) {
            tb.pair[i] = (e0 & 0xFF) | (e1 & 0xFF) << 8 | (l0 + l1) << 16 | 2u << 24;
        } else {
            tb.pair[i] = (e0 & 0xFF) | l0 << 16 | 1u << 24;
        }
    }
}

// The fast loop's state of one stream: p = next byte to load, bit = bits of *p already consumed
// (0..7), out = next output byte. A group loads 8 bytes at p (the caller makes sure they lie
// inside the encoded input) and makes four pair lookups (≤ 48 bits, ≤ 8 symbols; the caller
// makes sure 8 output bytes are free). A pair entry is stored as two bytes even when it holds
// one symbol; the next store overwrites the second. The state stays in registers because each
// of the four lanes is a separate set of locals.
inline void decode_group(const std::uint32_t* pair, const std::uint8_t*& p, unsigned& bit,
                         std::uint8_t*& out) {
    std::uint64_t buf = detail::load_be64(p) << bit;
    unsigned used = bit;
    for (int g = 0; g < 4; ++g) {
        const std::uint32_t e = pair[buf >> (64 - kBits)];
        std::memcpy(out, &e, 2);
        out += e >> 24;
        const unsigned len = (e >> 16) & 0xFF;
        buf <<= len;
        used += len;
    }
    p += used >> 3;
    bit = used & 7;
}

}  // namespace

namespace {

void put_varint(std::vector<std::uint8_t>& out, std::uint64_t n) {
    do {
        const std::uint64_t byte = n & 0x7F;
        n >>= 7;
        out.push_back(std::uint8_t(byte | (n != 0 ? 0x80 : 0)));
    } while (n != 0);
}

// LEB128 at encoded[pos]; nullopt when truncated or beyond 64 bits.
std::optional<std::uint64_t> get_varint(std::span<const std::uint8_t> encoded, std::size_t& pos) {
    std::uint64_t v = 0;
    for (int k = 0;; ++k) {
        if (pos >= encoded.size()) return std::nullopt;
        const std::uint8_t byte = encoded[pos++];
        if (k == 9 && byte > 1) return std::nullopt;
        v |= std::uint64_t{byte & 0x7Fu} << (7 * k);
        if ((byte & 0x80) == 0) return v;
    }
}

}  // namespace

std::vector<std::uint8_t> huffman4_encode_bytes(std::span<const std::uint8_t> data,
                                                std::span<const std::size_t> block_bytes) {
    std::vector<std::size_t> blocks;
    std::size_t covered = 0;
    for (std::size_t b : block_bytes) {
        const std::size_t take = std::min({b, kHuffman4MaxBlockSize, data.size() - covered});
        if (take == 0) continue;
        blocks.push_back(take);
        covered += take;
    }
    for (; covered < data.size(); covered += blocks.back()) {
        blocks.push_back(std::min(kHuffmanBlockSize, data.size() - covered));
    }
    std::vector<std::uint8_t> out;
    out.reserve(data.size() + data.size() / 2 + 64 + 4 * blocks.size());
    put_varint(out, data.size());
    put_varint(out, blocks.size());
    for (std::size_t b : blocks) put_varint(out, b);
    std::array<std::vector<std::uint8_t>, kStreams> scratch;
    std::size_t off = 0;
    for (std::size_t b : blocks) {
        encode_block(out, data.subspan(off, b), scratch);
        off += b;
    }
    return out;
}

Result<std::vector<std::uint8_t>> huffman4_decode_bytes(std::span<const std::uint8_t> encoded,
                                                        std::size_t max_output_bytes) {
    std::size_t pos = 0;
    const std::optional<std::uint64_t> declared = get_varint(encoded, pos);
    if (!declared) return corrupt("bad length varint", 0);
    if (*declared > max_output_bytes) {
        return make_error(ErrorKind::limit_exceeded,
                          "huffman4: declared length " + std::to_string(*declared) +
                              " bytes exceeds the limit of " + std::to_string(max_output_bytes));
    }
    const std::size_t total = std::size_t(*declared);
    const std::size_t count_at = pos;
    const std::optional<std::uint64_t> count = get_varint(encoded, pos);
    // Every block length takes at least one byte: a count beyond the input is corrupt, and the
    // table below is never larger than the input.
    if (!count || *count > encoded.size() - pos || (*count == 0) != (total == 0)) {
        return corrupt("bad block count", count_at);
    }
    std::vector<std::size_t> blocks(static_cast<std::size_t>(*count));
    std::size_t sum = 0;
    for (std::size_t& b : blocks) {
        const std::size_t at = pos;
        const std::optional<std::uint64_t> v = get_varint(encoded, pos);
        if (!v || *v == 0 || *v > kHuffman4MaxBlockSize || *v > total - sum) {
            return corrupt("bad block length", at);
        }
        b = std::size_t(*v);
        sum += b;
    }
    if (sum != total) return corrupt("block lengths do not add up to the length", count_at);
    std::vector<std::uint8_t> out;
    out.reserve(std::min(total, 8 * encoded.size() + kHuffmanBlockSize));
    auto tables = std::make_unique<Tables>();
    std::size_t off = 0;
    for (const std::size_t m : blocks) {
        const std::size_t this_off = off;
        off += m;
        BitReader hr(encoded.subspan(pos));
        Result<std::vector<std::uint8_t>> lengths = read_code_lengths(hr, 256);
        if (!lengths) return corrupt(lengths.error().message, pos);
        hr.align();
        const std::size_t block_at = pos;
        pos += hr.byte_position();
        std::size_t used = 0;
        int only = -1;
        for (std::size_t v = 0; v < 256; ++v) {
            if ((*lengths)[v] > kBits) {
                return corrupt("code length " + std::to_string((*lengths)[v]) +
                                   " above 12 for byte value " + std::to_string(v),
                               block_at);
            }
            if ((*lengths)[v] != 0) {
                ++used;
                only = int(v);
            }
        }
        if (Status st = check_code_lengths(*lengths); !st) {
            return corrupt(st.error().message, block_at);
        }
        if (used == 0) return corrupt("empty code for a non-empty block", block_at);
        out.resize(this_off + m);
        std::uint8_t* dst = out.data() + this_off;
        if (used == 1) {
            std::fill_n(dst, m, std::uint8_t(only));
            continue;
        }
        if (encoded.size() - pos < 4 * kStreams) return corrupt("truncated stream sizes", pos);
        std::array<std::size_t, kStreams> size{};
        std::size_t streams_bytes = 0;
        for (int k = 0; k < kStreams; ++k) {
            size[k] = get_u32le(encoded.data() + pos + 4 * k);
            streams_bytes += size[k];  // four 32-bit sizes: no overflow in 64 bits
        }
        pos += 4 * kStreams;
        if (streams_bytes > encoded.size() - pos) {
            return corrupt("stream sizes (" + std::to_string(streams_bytes) +
                               " bytes) beyond the end of the input",
                           pos - 4 * kStreams);
        }
        build_tables(*lengths, *tables);
        const std::uint32_t* pair = tables->pair.data();
        std::array<std::size_t, kStreams> stream_at{};
        std::array<const std::uint8_t*, kStreams> p{};
        std::array<unsigned, kStreams> bit{};
        std::array<std::uint8_t*, kStreams> o{}, o_end{};
        for (int k = 0; k < kStreams; ++k) {
            stream_at[k] = pos;
            p[k] = encoded.data() + pos;
            o[k] = dst + quarter_start(m, k);
            o_end[k] = dst + quarter_start(m, k + 1);
            pos += size[k];
        }
        // The four lanes together while each has 8 output bytes free and 8 input bytes to load
        // (a lane may read into the next stream: what it decodes from there is refused below,
        // as consuming past its own end), then each lane alone.
        {
            // Last byte a group may load from (no pointer is formed below the input's start).
            const std::uint8_t* const load_end =
                encoded.data() + (encoded.size() >= 8 ? encoded.size() - 8 : 0);
            const std::uint8_t *p0 = p[0], *p1 = p[1], *p2 = p[2], *p3 = p[3];
            unsigned b0 = 0, b1 = 0, b2 = 0, b3 = 0;
            std::uint8_t *o0 = o[0], *o1 = o[1], *o2 = o[2], *o3 = o[3];
            if (encoded.size() >= 8) {
                while (o_end[0] - o0 >= 8 && o_end[1] - o1 >= 8 && o_end[2] - o2 >= 8 &&
                       o_end[3] - o3 >= 8 && p0 <= load_end && p1 <= load_end &&
                       p2 <= load_end && p3 <= load_end) {
                    decode_group(pair, p0, b0, o0);
                    decode_group(pair, p1, b1, o1);
                    decode_group(pair, p2, b2, o2);
                    decode_group(pair, p3, b3, o3);
                }
            }
            p = {p0, p1, p2, p3};
            bit = {b0, b1, b2, b3};
            o = {o0, o1, o2, o3};
        }
        for (int k = 0; k < kStreams; ++k) {
            const std::uint8_t* const begin = encoded.data() + stream_at[k];
            const std::uint8_t* const load_end =
                encoded.data() + (encoded.size() >= 8 ? encoded.size() - 8 : 0);
            while (o_end[k] - o[k] >= 8 && encoded.size() >= 8 && p[k] <= load_end &&
                   std::size_t(p[k] - begin) < size[k]) {
                decode_group(pair, p[k], bit[k], o[k]);
            }
            const std::size_t consumed = std::size_t(p[k] - begin) * 8 + bit[k];
            if (consumed > size[k] * 8) {
                return corrupt("stream " + std::to_string(k) + " truncated", stream_at[k]);
            }
            // The rest through a checked reader that starts at the lane's byte.
            const std::size_t skipped = std::size_t(p[k] - begin);
            BitReader r(encoded.subspan(stream_at[k] + skipped, size[k] - skipped));
            r.skip(int(bit[k]));
            for (std::uint8_t* q = o[k]; q < o_end[k]; ++q) {
                const std::uint16_t e = tables->single[r.peek(kBits)];
                *q = std::uint8_t(e);
                r.skip(e >> 8);
            }
            if (r.overrun()) {
                return corrupt("stream " + std::to_string(k) + " truncated", stream_at[k]);
            }
            r.align();
            const std::size_t end = skipped + r.byte_position();
            if (end != size[k]) {
                return corrupt("stream " + std::to_string(k) + " ends " +
                                   std::to_string(size[k] - end) + " bytes before its stated size",
                               stream_at[k] + end);
            }
        }
    }
    if (pos != encoded.size()) {
        return corrupt(std::to_string(encoded.size() - pos) + " bytes after the end of the stream",
                       pos);
    }
    return out;
}

}  // namespace imgtool::codec
