// Huffman coding: package-merge code lengths (Larmore–Hirschberg 1990), canonical codes
// (RFC 1951 §3.2.2), encoder and two-level table decoder, run-length coded code-length sets
// (after RFC 1951 §3.2.7) and the block-wise byte-stream stage. See huffman.hpp for the contracts.
#include "codec/entropy/huffman.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <utility>

namespace imgtool::codec {

// ---------------------------------------------------------------------------------------------
// Package-merge.
//
// The coin-collector view: every used symbol i is a coin of weight freq_i at each of the levels
// 1..L (level d stands for a code bit at depth d). Level L's list is the leaves sorted by weight;
// the list of level d < L merges the leaves with the "packages" of level d+1 (sums of its items
// taken two by two in order). Choosing the 2n - 2 lightest items of level 1 and, recursively, the
// items inside the chosen packages yields the optimal lengths: len_i = the number of levels at
// which coin i is chosen.
//
// Every chosen set is a prefix of its level's list (packages take prefixes of the level below),
// and since the merge keeps the leaves in sorted order, the leaves in a prefix are the lightest
// ones. So it is enough to remember, per level, which list positions are leaves: walking down
// from level 1 with m items chosen, l_d = leaves among the first m, then m = 2 · (m - l_d) items
// of the next level. Symbol j (in sorted order) gets len_j = #{d : j < l_d}. Time and memory are
// O(n · L); only two weight lists are alive at a time.
// ---------------------------------------------------------------------------------------------

std::vector<std::uint8_t> huffman_code_lengths(std::span<const std::uint64_t> freqs, int max_len) {
    std::vector<std::uint8_t> lengths(freqs.size(), 0);
    std::vector<std::uint32_t> order;  // used symbols, to be sorted by (freq, index)
    std::uint64_t total = 0;
    bool total_overflow = false;
    for (std::size_t i = 0; i < freqs.size(); ++i) {
        if (freqs[i] == 0) continue;
        order.push_back(static_cast<std::uint32_t>(i));
        if (total > std::numeric_limits<std::uint64_t>::max() - freqs[i]) total_overflow = true;
        total += freqs[i];
    }
    const std::size_t n = order.size();
    if (n == 0) return lengths;
    if (n == 1) {
        lengths[order[0]] = 1;
        return lengths;
    }

    // Depth limit: at least 1, enough for n leaves, and never more than n - 1 (no optimal code
    // is deeper), which also keeps the work at O(n^2) for tiny alphabets with a large max_len.
    int needed = 0;
    while ((std::size_t{1} << needed) < n) ++needed;
    std::size_t limit = static_cast<std::size_t>(std::max({max_len, 1, needed}));
    limit = std::min(limit, n - 1);
    const int L = static_cast<int>(std::min<std::size_t>(limit, 63));

    // Every item of level d weighs at most (L - d + 1) · total; scale if that could overflow.
    int shift = 0;
    const std::uint64_t cap = (std::uint64_t{1} << 63) / static_cast<std::uint64_t>(L);
    if (total_overflow || total > cap) {
        // Find a shift so that the scaled total (each weight ≥ 1 adds at most n) stays below cap.
        shift = 1;
        for (;; ++shift) {
            std::uint64_t t = 0;
            bool over = false;
            for (std::uint32_t s : order) {
                t += std::max<std::uint64_t>(freqs[s] >> shift, 1);
                if (t > cap) {
                    over = true;
                    break;
                }
            }
            if (!over) break;
        }
    }
    auto weight = [&](std::uint32_t s) {
        return shift == 0 ? freqs[s] : std::max<std::uint64_t>(freqs[s] >> shift, 1);
    };

    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        const std::uint64_t wa = weight(a), wb = weight(b);
        return wa != wb ? wa < wb : a < b;
    });
    std::vector<std::uint64_t> leaf(n);
    for (std::size_t j = 0; j < n; ++j) leaf[j] = weight(order[j]);

    // is_leaf[(d - 1) * width + k]: whether item k of level d's list is a leaf (levels 1..L-1;
    // level L holds leaves only). Each list has at most n + (2n - 1) / 2 < 2n items.
    const std::size_t width = 2 * n;
    std::vector<std::uint8_t> is_leaf(static_cast<std::size_t>(L - 1) * width);
    std::vector<std::size_t> list_size(static_cast<std::size_t>(L) + 1);
    std::vector<std::uint64_t> below = leaf, cur;
    below.reserve(width);
    cur.reserve(width);
    list_size[static_cast<std::size_t>(L)] = n;
    for (int d = L - 1; d >= 1; --d) {
        const std::size_t packages = below.size() / 2;
        std::uint8_t* flags = is_leaf.data() + static_cast<std::size_t>(d - 1) * width;
        cur.clear();
        std::size_t a = 0, p = 0, k = 0;
        while (a < n || p < packages) {
            const bool take_leaf =
                p == packages || (a < n && leaf[a] <= below[2 * p] + below[2 * p + 1]);
            if (take_leaf) {
                cur.push_back(leaf[a++]);
                flags[k++] = 1;
            } else {
                cur.push_back(below[2 * p] + below[2 * p + 1]);
                ++p;
                flags[k++] = 0;
            }
        }
        list_size[static_cast<std::size_t>(d)] = cur.size();
        std::swap(below, cur);
    }

    // Walk down from level 1: count, per sorted symbol j, the levels where it is chosen.
    std::vector<int> diff(n + 1, 0);
    std::size_t m = 2 * n - 2;
    for (int d = 1; d <= L && m > 0; ++d) {
        std::size_t leaves;
        if (d == L) {
            leaves = m;  // level L is all leaves
        } else {
            const std::uint8_t* flags = is_leaf.data() + static_cast<std::size_t>(d - 1) * width;
            m = std::min(m, list_size[static_cast<std::size_t>(d)]);  // holds when n <= 2^L
            leaves = 0;
            for (std::size_t k = 0; k < m; ++k) leaves += flags[k];
        }
        leaves = std::min(leaves, n);
        diff[0] += 1;
        diff[leaves] -= 1;
        m = 2 * (m - leaves);
    }
    int run = 0;
    for (std::size_t j = 0; j < n; ++j) {
        run += diff[j];
        lengths[order[j]] = static_cast<std::uint8_t>(run);
    }
    return lengths;
}

// ---------------------------------------------------------------------------------------------
// Validation and canonical codes.
// ---------------------------------------------------------------------------------------------

Status check_code_lengths(std::span<const std::uint8_t> lengths) {
    std::uint64_t kraft = 0;  // in units of 2^-15
    std::size_t used = 0;
    int single_length = 0;
    for (std::size_t s = 0; s < lengths.size(); ++s) {
        const int len = lengths[s];
        if (len == 0) continue;
        if (len > kMaxCodeLength) {
            return make_error(ErrorKind::corrupt_data,
                              "code length " + std::to_string(len) + " of symbol " +
                                  std::to_string(s) + " exceeds " +
                                  std::to_string(kMaxCodeLength));
        }
        kraft += std::uint64_t{1} << (kMaxCodeLength - len);
        ++used;
        single_length = len;
    }
    constexpr std::uint64_t one = std::uint64_t{1} << kMaxCodeLength;
    if (kraft > one) {
        return make_error(ErrorKind::corrupt_data, "over-subscribed Huffman code (Kraft sum > 1)");
    }
    if (used == 1) {
        if (single_length != 1) {
            return make_error(ErrorKind::corrupt_data,
                              "single-symbol Huffman code must have length 1");
        }
        return Status::success();
    }
    if (used >= 2 && kraft != one) {
        return make_error(ErrorKind::corrupt_data, "incomplete Huffman code (Kraft sum < 1)");
    }
    return Status::success();
}

std::vector<std::uint32_t> canonical_codes(std::span<const std::uint8_t> lengths) {
    constexpr int kMax = 32;
    std::array<std::uint64_t, kMax + 1> count{};
    for (std::uint8_t len : lengths) {
        if (len > 0 && len <= kMax) ++count[len];
    }
    // RFC 1951 §3.2.2 step 2: the smallest code of each length.
    std::array<std::uint64_t, kMax + 1> next{};
    std::uint64_t code = 0;
    for (int bits = 1; bits <= kMax; ++bits) {
        code = (code + count[static_cast<std::size_t>(bits - 1)]) << 1;  // count[0] == 0
        next[static_cast<std::size_t>(bits)] = code;
    }
    // Step 3: consecutive values per length, in symbol order.
    std::vector<std::uint32_t> codes(lengths.size(), 0);
    for (std::size_t s = 0; s < lengths.size(); ++s) {
        const int len = lengths[s];
        if (len == 0 || len > kMax) continue;
        const std::uint64_t mask = (std::uint64_t{1} << len) - 1;
        codes[s] = static_cast<std::uint32_t>(next[static_cast<std::size_t>(len)]++ & mask);
    }
    return codes;
}

// ---------------------------------------------------------------------------------------------
// Encoder and decoder tables.
// ---------------------------------------------------------------------------------------------

Result<HuffmanEncoder> HuffmanEncoder::from_lengths(std::span<const std::uint8_t> lengths) {
    if (Status st = check_code_lengths(lengths); !st) {
        return make_error(ErrorKind::invalid_argument, st.error().message);
    }
    const std::vector<std::uint32_t> codes = canonical_codes(lengths);
    HuffmanEncoder enc;
    enc.table_.resize(lengths.size());
    for (std::size_t s = 0; s < lengths.size(); ++s) enc.table_[s] = codes[s] << 8 | lengths[s];
    return enc;
}

Result<HuffmanDecoder> HuffmanDecoder::from_lengths(std::span<const std::uint8_t> lengths) {
    if (lengths.size() > kMaxAlphabetSize) {
        return make_error(ErrorKind::limit_exceeded,
                          "Huffman alphabet of " + std::to_string(lengths.size()) +
                              " symbols exceeds " + std::to_string(kMaxAlphabetSize));
    }
    if (Status st = check_code_lengths(lengths); !st) return st.error();

    HuffmanDecoder dec;
    for (std::size_t s = 0; s < lengths.size(); ++s) {
        if (lengths[s] == 0) continue;
        dec.max_length_ = std::max<int>(dec.max_length_, lengths[s]);
        ++dec.used_;
        dec.only_symbol_ = static_cast<int>(s);
    }
    if (dec.used_ != 1) dec.only_symbol_ = -1;
    const int root = std::clamp(dec.max_length_, 1, kRootBits);
    dec.root_bits_ = root;
    const std::vector<std::uint32_t> codes = canonical_codes(lengths);

    // Second-level tables: one per root prefix of longer codes, as wide as its longest code.
    std::vector<std::uint8_t> sub_bits(std::size_t{1} << root, 0);
    for (std::size_t s = 0; s < lengths.size(); ++s) {
        const int len = lengths[s];
        if (len <= root) continue;
        const std::uint32_t prefix = codes[s] >> (len - root);
        sub_bits[prefix] = static_cast<std::uint8_t>(std::max<int>(sub_bits[prefix], len - root));
    }
    dec.table_.assign(std::size_t{1} << root, 0);
    std::size_t offset = dec.table_.size();
    for (std::size_t prefix = 0; prefix < sub_bits.size(); ++prefix) {
        if (sub_bits[prefix] == 0) continue;
        dec.table_[prefix] = static_cast<std::uint32_t>(offset << 8) | kLink | sub_bits[prefix];
        offset += std::size_t{1} << sub_bits[prefix];
    }
    dec.table_.resize(offset, 0);

    for (std::size_t s = 0; s < lengths.size(); ++s) {
        const int len = lengths[s];
        if (len == 0) continue;
        const std::uint32_t sym = static_cast<std::uint32_t>(s) << 8;
        if (len <= root) {
            const std::size_t start = std::size_t{codes[s]} << (root - len);
            const std::size_t n = std::size_t{1} << (root - len);
            std::fill_n(dec.table_.begin() + static_cast<std::ptrdiff_t>(start), n,
                        sym | static_cast<std::uint32_t>(len));
        } else {
            const int rem = len - root;
            const std::uint32_t link = dec.table_[codes[s] >> rem];
            const int sb = static_cast<int>(link & 0x7F);
            const std::size_t base = link >> 8;
            const std::size_t low = codes[s] & ((std::uint32_t{1} << rem) - 1);
            const std::size_t start = base + (low << (sb - rem));
            const std::size_t n = std::size_t{1} << (sb - rem);
            std::fill_n(dec.table_.begin() + static_cast<std::ptrdiff_t>(start), n,
                        sym | static_cast<std::uint32_t>(rem));
        }
    }
    return dec;
}

// ---------------------------------------------------------------------------------------------
// Code-length serialization.
// ---------------------------------------------------------------------------------------------

namespace {

constexpr int kClAlphabet = 20;
constexpr int kClMaxLength = 7;
constexpr std::array<std::uint8_t, kClAlphabet> kClOrder = {16, 17, 18, 19, 0, 8,  7, 9, 6,  10,
                                                            5,  11, 4,  12, 3, 13, 2, 14, 1, 15};
// Extra bits and run base of the run symbols 16..19.
constexpr std::array<int, 4> kRunExtra = {2, 3, 7, 16};
constexpr std::array<std::size_t, 4> kRunBase = {3, 3, 11, 139};

struct ClToken {
    std::uint8_t symbol;
    std::uint32_t extra;
};

std::vector<ClToken> tokenize_lengths(std::span<const std::uint8_t> lengths) {
    std::vector<ClToken> out;
    std::size_t i = 0;
    const std::size_t n = lengths.size();
    while (i < n) {
        const std::uint8_t len = lengths[i];
        std::size_t run = 1;
        while (i + run < n && lengths[i + run] == len) ++run;
        i += run;
        if (len == 0) {
            while (run > 0) {
                if (run >= 139) {
                    const std::size_t take = std::min<std::size_t>(run, 139 + 65535);
                    out.push_back({19, static_cast<std::uint32_t>(take - 139)});
                    run -= take;
                } else if (run >= 11) {
                    out.push_back({18, static_cast<std::uint32_t>(run - 11)});
                    run = 0;
                } else if (run >= 3) {
                    out.push_back({17, static_cast<std::uint32_t>(run - 3)});
                    run = 0;
                } else {
                    out.push_back({0, 0});
                    --run;
                }
            }
        } else {
            out.push_back({len, 0});
            --run;
            while (run >= 3) {
                const std::size_t take = std::min<std::size_t>(run, 6);
                out.push_back({16, static_cast<std::uint32_t>(take - 3)});
                run -= take;
            }
            for (; run > 0; --run) out.push_back({len, 0});
        }
    }
    return out;
}

}  // namespace

void write_code_lengths(BitWriter& w, std::span<const std::uint8_t> lengths) {
    const std::vector<ClToken> tokens = tokenize_lengths(lengths);
    std::array<std::uint64_t, kClAlphabet> freq{};
    for (const ClToken& t : tokens) ++freq[t.symbol];
    const std::vector<std::uint8_t> cl_lengths = huffman_code_lengths(freq, kClMaxLength);

    int count = kClAlphabet;
    while (count > 4 && cl_lengths[kClOrder[static_cast<std::size_t>(count - 1)]] == 0) --count;
    w.put(static_cast<std::uint64_t>(count - 4), 5);
    for (int k = 0; k < count; ++k) w.put(cl_lengths[kClOrder[static_cast<std::size_t>(k)]], 3);

    const std::vector<std::uint32_t> codes = canonical_codes(cl_lengths);
    // A single used CL symbol still writes its 1-bit code, so the reader needs no special case.
    for (const ClToken& t : tokens) {
        w.put(codes[t.symbol], cl_lengths[t.symbol]);
        if (t.symbol >= 16) w.put(t.extra, kRunExtra[t.symbol - 16u]);
    }
}

Result<std::vector<std::uint8_t>> read_code_lengths(BitReader& r, std::size_t alphabet_size) {
    if (alphabet_size > kMaxAlphabetSize) {
        return make_error(ErrorKind::limit_exceeded,
                          "code lengths: alphabet of " + std::to_string(alphabet_size) +
                              " symbols exceeds " + std::to_string(kMaxAlphabetSize));
    }
    const int count = static_cast<int>(r.get(5)) + 4;
    if (count > kClAlphabet) {
        return make_error(ErrorKind::corrupt_data,
                          "code lengths: " + std::to_string(count) +
                              " code-length codes (at most 20) near byte " +
                              std::to_string(r.byte_position()));
    }
    std::array<std::uint8_t, kClAlphabet> cl_lengths{};
    for (int k = 0; k < count; ++k) {
        cl_lengths[kClOrder[static_cast<std::size_t>(k)]] = static_cast<std::uint8_t>(r.get(3));
    }
    if (Status st = r.check("code lengths"); !st) return st.error();
    Result<HuffmanDecoder> cl = HuffmanDecoder::from_lengths(cl_lengths);
    if (!cl) {
        return make_error(ErrorKind::corrupt_data,
                          "code lengths: bad code-length code: " + cl.error().message);
    }

    std::vector<std::uint8_t> lengths(alphabet_size, 0);
    std::size_t i = 0;
    int prev = -1;
    while (i < alphabet_size) {
        const int sym = cl->decode(r);
        if (r.overrun()) break;
        if (sym < 0) {
            return make_error(ErrorKind::corrupt_data, "code lengths: invalid code at byte " +
                                                           std::to_string(r.byte_position()));
        }
        if (sym < 16) {
            lengths[i++] = static_cast<std::uint8_t>(sym);
            prev = sym;
            continue;
        }
        const std::size_t run =
            kRunBase[static_cast<std::size_t>(sym - 16)] + r.get(kRunExtra[static_cast<std::size_t>(sym - 16)]);
        int value = 0;
        if (sym == 16) {
            if (prev < 0) {
                return make_error(ErrorKind::corrupt_data,
                                  "code lengths: repeat without a previous length at byte " +
                                      std::to_string(r.byte_position()));
            }
            value = prev;
        }
        if (run > alphabet_size - i) {
            return make_error(ErrorKind::corrupt_data,
                              "code lengths: run past the end of the alphabet at byte " +
                                  std::to_string(r.byte_position()));
        }
        std::fill_n(lengths.begin() + static_cast<std::ptrdiff_t>(i), run,
                    static_cast<std::uint8_t>(value));
        i += run;
        prev = value;
    }
    if (Status st = r.check("code lengths"); !st) return st.error();
    return lengths;
}

// ---------------------------------------------------------------------------------------------
// Byte-stream stage.
// ---------------------------------------------------------------------------------------------

namespace {

void encode_block(BitWriter& w, std::span<const std::uint8_t> block) {
    // Four interleaved histograms: runs of one value do not serialize on one counter.
    std::array<std::array<std::uint32_t, 256>, 4> part{};
    const std::size_t n4 = block.size() / 4 * 4;
    for (std::size_t i = 0; i < n4; i += 4) {
        ++part[0][block[i]];
        ++part[1][block[i + 1]];
        ++part[2][block[i + 2]];
        ++part[3][block[i + 3]];
    }
    for (std::size_t i = n4; i < block.size(); ++i) ++part[0][block[i]];
    std::array<std::uint64_t, 256> freq{};
    for (std::size_t v = 0; v < 256; ++v) {
        freq[v] = std::uint64_t{part[0][v]} + part[1][v] + part[2][v] + part[3][v];
    }
    const std::vector<std::uint8_t> lengths = huffman_code_lengths(freq, kMaxCodeLength);
    write_code_lengths(w, lengths);
    std::size_t used = 0;
    for (std::uint8_t len : lengths) used += len != 0;
    if (used <= 1) return;  // a single distinct value: its count is implied by the length

    // The limited code of 256 symbols always passes check_code_lengths.
    Result<HuffmanEncoder> enc = HuffmanEncoder::from_lengths(lengths);
    const std::span<const std::uint32_t> t = enc->table();
    const std::uint8_t* p = block.data();
    const std::size_t n = block.size();
    std::size_t i = 0;
    // Three codes (≤ 45 bits) per put.
    for (; i + 3 <= n; i += 3) {
        const std::uint32_t a = t[p[i]], b = t[p[i + 1]], c = t[p[i + 2]];
        const int lb = static_cast<int>(b & 0xFF), lc = static_cast<int>(c & 0xFF);
        const std::uint64_t bits = (std::uint64_t{a >> 8} << (lb + lc)) |
                                   (std::uint64_t{b >> 8} << lc) | (c >> 8);
        w.put(bits, static_cast<int>(a & 0xFF) + lb + lc);
    }
    for (; i < n; ++i) w.put(t[p[i]] >> 8, static_cast<int>(t[p[i]] & 0xFF));
}

}  // namespace

std::vector<std::uint8_t> huffman_encode_bytes(std::span<const std::uint8_t> data) {
    BitWriter w;
    std::uint64_t n = data.size();
    do {
        const std::uint64_t byte = n & 0x7F;
        n >>= 7;
        w.put(byte | (n != 0 ? 0x80 : 0), 8);
    } while (n != 0);
    for (std::size_t off = 0; off < data.size(); off += kHuffmanBlockSize) {
        encode_block(w, data.subspan(off, std::min(kHuffmanBlockSize, data.size() - off)));
    }
    return w.finish();
}

Result<std::vector<std::uint8_t>> huffman_decode_bytes(std::span<const std::uint8_t> encoded,
                                                       std::size_t max_output_bytes) {
    BitReader r(encoded);
    std::uint64_t declared = 0;
    for (int k = 0;; ++k) {
        const std::uint32_t byte = r.get(8);
        if (Status st = r.check("huffman"); !st) return st.error();
        if (k == 9 && byte > 1) {
            return make_error(ErrorKind::corrupt_data, "huffman: length varint overflows 64 bits");
        }
        declared |= std::uint64_t{byte & 0x7F} << (7 * k);
        if ((byte & 0x80) == 0) break;  // the tenth byte is <= 1, so the loop ends there
    }
    if (declared > max_output_bytes) {
        return make_error(ErrorKind::limit_exceeded,
                          "huffman: declared length " + std::to_string(declared) +
                              " bytes exceeds the limit of " + std::to_string(max_output_bytes));
    }
    const std::size_t total = static_cast<std::size_t>(declared);

    std::vector<std::uint8_t> out;
    for (std::size_t off = 0; off < total; off += kHuffmanBlockSize) {
        const std::size_t n = std::min(kHuffmanBlockSize, total - off);
        Result<std::vector<std::uint8_t>> lengths = read_code_lengths(r, 256);
        if (!lengths) {
            Error e = lengths.error();
            e.message = "huffman: " + e.message;
            return e;
        }
        Result<HuffmanDecoder> dec = HuffmanDecoder::from_lengths(*lengths);
        if (!dec) return make_error(ErrorKind::corrupt_data, "huffman: " + dec.error().message);
        if (dec->used_symbols() == 0) {
            return make_error(ErrorKind::corrupt_data,
                              "huffman: empty code for a non-empty block at byte " +
                                  std::to_string(r.byte_position()));
        }
        out.resize(off + n);
        std::uint8_t* dst = out.data() + off;
        if (dec->used_symbols() == 1) {
            std::fill_n(dst, n, static_cast<std::uint8_t>(dec->only_symbol()));
            continue;
        }
        const HuffmanDecoder& d = *dec;
        std::size_t i = 0;
        bool bad = false;
        for (; i + 3 <= n; i += 3) {
            r.refill();
            const int a = d.decode_fast(r);
            const int b = d.decode_fast(r);
            const int c = d.decode_fast(r);
            if ((a | b | c) < 0) [[unlikely]] {
                bad = true;
                break;
            }
            dst[i] = static_cast<std::uint8_t>(a);
            dst[i + 1] = static_cast<std::uint8_t>(b);
            dst[i + 2] = static_cast<std::uint8_t>(c);
        }
        for (; !bad && i < n; ++i) {
            const int s = d.decode(r);
            if (s < 0) bad = true;
            else dst[i] = static_cast<std::uint8_t>(s);
        }
        if (bad) {
            // An invalid code reached through zero padding is really a truncation.
            if (Status st = r.check("huffman"); !st) return st.error();
            return make_error(ErrorKind::corrupt_data,
                              "huffman: invalid code at byte " + std::to_string(r.byte_position()));
        }
        if (Status st = r.check("huffman"); !st) return st.error();
    }
    r.align();
    if (r.byte_position() != encoded.size()) {
        return make_error(ErrorKind::corrupt_data,
                          "huffman: " + std::to_string(encoded.size() - r.byte_position()) +
                              " bytes after the end of the stream at byte " +
                              std::to_string(r.byte_position()));
    }
    return out;
}

}  // namespace imgtool::codec
