// Internal to the context coder (codec/lossless/context_coder.hpp): its two entropy back ends
// and their bit I/O — static rANS over hybrid tokens in activity contexts (AnsWriter collects the
// symbols and counts, then writes the tables and the stream; AnsReader decodes), and T.87's
// Golomb–Rice codes with the J-table run codes (A.5, A.7.1). Both sides offer residual() and
// run() to the shared per-sample loop in context_coder.cpp.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <vector>

#include "codec/entropy/bit_io.hpp"
#include "codec/entropy/rans.hpp"
#include "codec/lossless/detail/context_model.hpp"

namespace imgtool::codec::ctx {

// Errval (sign-corrected, reduced to [−RANGE/2, RANGE/2]) → 0, 1, 2, ... for the ANS tokens.
// Both without a branch (the sign is a coin flip on photographs, and a mispredicted branch costs
// as much as the rest of a sample): 2e XOR (e >> 31), and (v >> 1) XOR −(v & 1).
inline std::uint32_t fold(int e) { return std::uint32_t(2 * e) ^ std::uint32_t(e >> 31); }
inline int unfold(std::uint32_t v) { return int(v >> 1) ^ -int(v & 1u); }

// MSB-first bits without data-dependent branches: put() ORs n ≤ 32 bits into a 64-bit
// accumulator and stores the whole bytes with one unaligned 8-byte store every time; room is
// reserved per row (reserve()).
class RawBitWriter {
public:
    void reserve(std::size_t bytes) {
        if (buf_.size() < pos_ + bytes + 16) buf_.resize(std::max(2 * buf_.size(), pos_ + bytes + 16));
    }
    void put(std::uint64_t bits, int n) {
        acc_ |= (bits << (63 - used_ - n)) << 1;  // two shifts: n = 0 puts nothing
        used_ += n;
        detail::store_be64(buf_.data() + pos_, acc_);
        pos_ += std::size_t(used_ >> 3);
        acc_ <<= (used_ & ~7);
        used_ &= 7;
    }
    std::vector<std::uint8_t> finish() {
        reserve(16);
        if (used_ > 0) {
            detail::store_be64(buf_.data() + pos_, acc_);
            ++pos_;
        }
        buf_.resize(pos_);
        pos_ = 0, used_ = 0, acc_ = 0;
        return std::move(buf_);
    }

private:
    std::vector<std::uint8_t> buf_;
    std::size_t pos_ = 0;
    std::uint64_t acc_ = 0;
    int used_ = 0;
};

// MSB-first bits from a buffer padded with 8 zero bytes, for the decoder's hot loop: every
// member is 64-bit (no int member that the int32 sample stores could alias) and refilling is
// inline and branch-light; reading past the end yields zeros, and overrun() tells.
class PaddedBitReader {
public:
    PaddedBitReader() = default;
    // Reads a copy of `data` in `storage`, which the caller keeps alive (trivially copyable).
    PaddedBitReader(std::span<const std::uint8_t> data, std::vector<std::uint8_t>& storage) : size_(data.size()) {
        storage.assign(data.begin(), data.end());
        storage.resize(data.size() + 8, 0);
        data_ = storage.data();
    }
    // n ≤ 24 bits.
    std::uint32_t get(std::int64_t n) {
        if (avail_ < n) {
            const std::size_t at = pos_ < size_ ? pos_ : size_;
            buf_ |= detail::load_be64(data_ + at) >> avail_;
            const std::uint64_t took = std::uint64_t(63 - avail_) >> 3;
            pos_ += took;
            avail_ += std::int64_t(took) * 8;
        }
        const auto v = static_cast<std::uint32_t>((buf_ >> 1) >> (63 - n));
        buf_ <<= n;
        avail_ -= n;
        return v;
    }
    std::uint64_t bits_consumed() const { return pos_ * 8 - std::uint64_t(avail_); }
    bool overrun() const { return bits_consumed() > size_ * 8; }
    // Whole bytes used (a partly used byte counts).
    std::uint64_t bytes_used() const { return (bits_consumed() + 7) / 8; }

private:
    const std::uint8_t* data_ = nullptr;
    std::uint64_t size_ = 0, pos_ = 0, buf_ = 0;
    std::int64_t avail_ = 0;
};

// ---- ANS back end ----

// Bits of a frequency table in write_rans_frequencies' form.
inline double table_bits(std::span<const std::uint16_t> f) {
    std::size_t used = f.size();
    while (used > 1 && f[used - 1] == 0) --used;
    double bits = 6;
    for (std::size_t s = 0; s + 1 < used; ++s) bits += 2 * std::bit_width(std::uint32_t(f[s]) + 1) - 1;
    return bits;
}

// Bits of coding `counts` with their normalised frequencies, plus the table.
inline double coded_bits(std::span<const std::uint64_t> counts) {
    const std::vector<std::uint16_t> f = rans_normalize(counts);
    double bits = table_bits(f);
    for (std::size_t s = 0; s < counts.size(); ++s) {
        if (counts[s]) bits += double(counts[s]) * (kRansProbBits - std::log2(double(f[s])));
    }
    return bits;
}

// The grouping of one channel's activity classes into runs of consecutive classes with one table
// each that minimises coded_bits (dynamic programme over the classes), as a bit mask: bit
// kActivityClasses − 1 − k set when a group starts at class k (the top bit always).
inline std::uint32_t group_classes(std::span<const std::uint64_t> counts) {
    constexpr int K = kActivityClasses;
    double best[K + 1];
    int from[K + 1];
    best[0] = 0;
    for (int j = 1; j <= K; ++j) {
        best[j] = 1e300;
        std::vector<std::uint64_t> sum(kTokens, 0);
        for (int i = j - 1; i >= 0; --i) {  // group [i, j)
            for (unsigned t = 0; t < kTokens; ++t) sum[t] += counts[std::size_t(i) * kTokens + t];
            const double cost = best[i] + coded_bits(sum);
            if (cost < best[j]) best[j] = cost, from[j] = i;
        }
    }
    std::uint32_t starts = 0;
    for (int j = K; j > 0; j = from[j]) starts |= 1u << (K - 1 - from[j]);
    return starts;
}


// The hybrid tokens of values below 4096 (almost all), by table.
struct SmallTokens {
    std::array<std::uint8_t, 4096> token{};
    constexpr SmallTokens() {
        for (std::uint32_t v = 0; v < 4096; ++v) {
            const int e = std::bit_width(v | 16u) - 1;
            token[v] = static_cast<std::uint8_t>(v < 16 ? v : 16u + 2u * unsigned(e - 4) + ((v >> (e - 1)) & 1u));
        }
    }
};
inline constexpr SmallTokens kSmallTokens{};

// A growable buffer that leaves new memory uninitialised (the encoder's buffers are written
// before they are read; zeroing them cost as much as a pass over the image).
template <class T>
class UninitBuffer {
public:
    T* data() { return data_.get(); }
    const T* data() const { return data_.get(); }
    // Room for `needed` elements, keeping the first `used`.
    void reserve(std::size_t used, std::size_t needed) {
        if (needed <= capacity_) return;
        const std::size_t cap = std::max(needed, 2 * capacity_);
        std::unique_ptr<T[]> grown(new T[cap]);
        if (used > 0) std::memcpy(grown.get(), data_.get(), used * sizeof(T));
        data_ = std::move(grown);
        capacity_ = cap;
    }

private:
    std::unique_ptr<T[]> data_;
    std::size_t capacity_ = 0;
};

// Where the encoder's symbols go, in coding order: the token and context of each (for the
// rANS pass, which runs backwards), the token counts per context, and the raw bits (MSB first,
// whole bytes stored as they fill: RawBitWriter's bytes). Trivially copyable: a row's worth of
// symbols goes through a local copy whose state stays in registers.
struct TokenSink {
    std::uint8_t* tokens;
    std::uint8_t* contexts;
    std::uint64_t* counts;  // kTokens per context
    std::uint8_t* raw;
    std::size_t n = 0, pos = 0;  // symbols, whole raw bytes
    std::uint64_t acc = 0;       // raw bits not yet whole bytes, from the top
    std::int64_t used = 0;       // their number (< 8)

    [[gnu::always_inline]] void put(std::uint32_t context, std::uint32_t v) {
        const unsigned token = v < 4096 ? kSmallTokens.token[v] : hybrid_token(v).token;
        const int nb = kHybridDecode.bits[token];
        const std::uint32_t bits = v - kHybridDecode.base[token];
        ++counts[context * kTokens + token];
        tokens[n] = static_cast<std::uint8_t>(token);
        contexts[n] = static_cast<std::uint8_t>(context);
        ++n;
        acc |= (std::uint64_t(bits) << (63 - used - nb)) << 1;  // two shifts: nb = 0 puts nothing
        used += nb;
        detail::store_be64(raw + pos, acc);
        pos += std::size_t(used >> 3);
        acc <<= (used & ~7);
        used &= 7;
    }
};

// Two ways in: the shared loop of context_coder.cpp records (context << 24 | value) per symbol
// (residual(), run()), tokenised in finish(); the spatial encoder in passes puts its symbols
// into the sink directly (reserve_symbols(), then a local copy of `sink`). finish() writes the
// tables and runs the rANS pass over the tokens.
struct AnsWriter {
    int channels;
    std::vector<std::uint32_t> records;  // context << 24 | value, in coding order
    std::uint32_t* out = nullptr;        // the next record
    TokenSink sink{};
    UninitBuffer<std::uint8_t> tokens_, contexts_, raw_;
    std::vector<std::uint64_t> counts_;

    explicit AnsWriter(int c) : channels(c), counts_((std::size_t(c) * kActivityClasses + 1) * kTokens, 0) {
        sink.counts = counts_.data();
        reserve_symbols(0);
    }
    // Room for n more symbols in the sink (the pointers in `sink` may move).
    void reserve_symbols(std::size_t n) {
        const std::size_t need = sink.n + n + 64;
        tokens_.reserve(sink.n, need);
        contexts_.reserve(sink.n, need);
        raw_.reserve(sink.pos, 3 * need + 16);  // ≤ 18 raw bits per symbol, and an 8-byte store
        sink.tokens = tokens_.data(), sink.contexts = contexts_.data(), sink.raw = raw_.data();
    }
    // Room for n more records.
    void reserve_row(int n) {
        const std::size_t used = std::size_t(out - records.data());
        if (records.size() < used + std::size_t(n)) records.resize(std::max(2 * records.size(), used + std::size_t(n)));
        out = records.data() + used;
    }
    static constexpr bool kUsesA = false;  // the statistic A is for Golomb codes only
    int run_context() const { return channels * kActivityClasses; }
    [[gnu::always_inline]] void residual(int channel, int act, const ContextStats&, int errval) {
        *out++ = std::uint32_t(channel * kActivityClasses + kActivity(act)) << 24 | fold(errval);
    }
    void run(int length, int) { *out++ = std::uint32_t(run_context()) << 24 | std::uint32_t(length); }

    std::vector<std::uint8_t> finish(std::vector<std::uint8_t> out_bytes) {
        const int contexts = run_context() + 1;
        if (!records.empty()) {  // the shared loop's records into the sink
            const std::size_t n = std::size_t(out - records.data());
            reserve_symbols(n);
            TokenSink local = sink;
            for (std::size_t i = 0; i < n; ++i) local.put(records[i] >> 24, records[i] & 0xFFFFFFu);
            sink = local;
        }
        if (sink.used > 0) {  // the last partial byte
            detail::store_be64(sink.raw + sink.pos, sink.acc);
            ++sink.pos;
            sink.used = 0;
        }
        const std::vector<std::uint64_t>& counts = counts_;
        // Per channel, consecutive activity classes share a table where the bits a table costs
        // exceed what separate statistics save (small images, rarely used classes).
        BitWriter head;
        std::vector<int> table_of(std::size_t(run_context()) + 1);
        std::vector<std::vector<std::uint64_t>> merged;
        for (int c = 0; c < channels; ++c) {
            const std::uint32_t starts = group_classes(std::span(counts).subspan(
                std::size_t(c) * kActivityClasses * kTokens, std::size_t(kActivityClasses) * kTokens));
            head.put(starts, kActivityClasses);
            for (int k = 0; k < kActivityClasses; ++k) {
                if (starts >> (kActivityClasses - 1 - k) & 1u) merged.emplace_back(kTokens, 0);
                table_of[std::size_t(c * kActivityClasses + k)] = int(merged.size()) - 1;
                for (unsigned t = 0; t < kTokens; ++t) {
                    merged.back()[t] += counts[(std::size_t(c) * kActivityClasses + std::size_t(k)) * kTokens + t];
                }
            }
        }
        merged.emplace_back(counts.end() - kTokens, counts.end());  // the run context
        table_of.back() = int(merged.size()) - 1;
        std::vector<RansTable> tables;
        for (const auto& m : merged) {
            const std::vector<std::uint16_t> f = rans_normalize(m);
            write_rans_frequencies(head, f);
            tables.push_back(*RansTable::from_frequencies(f, false));
        }
        const std::vector<std::uint8_t> h = head.finish();
        out_bytes.insert(out_bytes.end(), h.begin(), h.end());
        std::vector<const RansTable*> table_of_context(static_cast<std::size_t>(contexts));
        std::vector<std::uint8_t> state_of_context(static_cast<std::size_t>(contexts));
        for (int k = 0; k < contexts; ++k) {
            table_of_context[std::size_t(k)] = &tables[std::size_t(table_of[std::size_t(k)])];
            state_of_context[std::size_t(k)] = static_cast<std::uint8_t>(k < run_context() ? k / kActivityClasses : 0);
        }
        RansEncoder enc(channels);
        enc.put_reversed(std::span<const std::uint8_t>(tokens_.data(), sink.n), std::span<const std::uint8_t>(contexts_.data(), sink.n),
                         table_of_context, state_of_context);
        const std::vector<std::uint8_t> stream = enc.finish();
        for (int b = 0; b < 8; ++b) out_bytes.push_back(static_cast<std::uint8_t>(std::uint64_t(stream.size()) >> (8 * b)));
        out_bytes.insert(out_bytes.end(), stream.begin(), stream.end());
        out_bytes.insert(out_bytes.end(), raw_.data(), raw_.data() + sink.pos);
        return out_bytes;
    }
};

// Trivially copyable (pointers into storage that ctx_decode keeps, and integers): the decoding
// loop works on a local copy, whose members the compiler keeps in registers.
struct AnsReader {
    int channels;
    const std::uint8_t* symbols;     // per table kRansTotal slot symbols (RansTable::symbol_of_slot)
    const std::uint32_t* freq_cum;   // per table kRansMaxAlphabet entries (RansTable::freq_cum)
    const std::uint16_t* table_of_activity;  // per channel 4096 entries: the table of min(activity, 4095)
    std::uint32_t run_table;
    RansDecoder dec;
    PaddedBitReader raw;
    std::int64_t max_errval;  // per plane: |Errval| ≤ RANGE / 2; larger values are damage
    // Nonzero after damage; 64-bit, not bool: a bool store may alias anything, and the loop's
    // other members would be reloaded after each one.
    std::uint64_t bad = 0;

    static constexpr bool kLocalCopy = true;
    static constexpr bool kUsesA = false;
    [[gnu::always_inline]] std::uint32_t value(std::size_t t, int state) {
        const unsigned token = dec.get(state, symbols + t * kRansTotal, freq_cum + t * kRansMaxAlphabet);
        const int nb = hybrid_raw_bits(token);
        return hybrid_value(token, raw.get(nb));
    }
    [[gnu::always_inline]] int residual(int channel, int act, const ContextStats&) {
        const std::size_t t = table_of_activity[std::size_t(channel) * 4096 + std::size_t(std::min(act, 4095))];
        const std::uint32_t v = value(t, channel);
        bad |= std::uint64_t(v > std::uint32_t(2 * max_errval));
        return unfold(v);
    }
    [[gnu::always_inline]] int run(int max) {
        const std::uint32_t r = value(run_table, 0);
        if (r > std::uint32_t(max)) {
            bad = 1;
            return max;
        }
        return int(r);
    }
};

// ---- Golomb–Rice back end (T.87 A.5, A.7.1) ----------------------------------------------------

struct GolombParams {
    int limit = 0, qbpp = 0;
};

// LIMIT = 2·(bpp + max(8, bpp)) and qbpp = ceil(log2 RANGE) (A.2.1), per plane range.
inline GolombParams golomb_params(int range) {
    int qbpp = 0;
    while ((1 << qbpp) < range) ++qbpp;
    const int bpp = std::max(2, qbpp);
    return {2 * (bpp + std::max(8, bpp)), qbpp};
}

// MErrval (A.5.2, with the k = 0 remapping of A.5.2's last paragraph).
inline std::uint32_t map_errval(int e, int k, const ContextStats& s) {
    if (k == 0 && 2 * s.b <= -s.n) return e >= 0 ? std::uint32_t(2 * e + 1) : std::uint32_t(-2 * (e + 1));
    return fold(e);
}
inline int unmap_errval(std::uint32_t m, int k, const ContextStats& s) {
    if (k == 0 && 2 * s.b <= -s.n) return (m & 1u) ? int(m >> 1) : -int(m >> 1) - 1;
    return unfold(m);
}

struct GolombWriter {
    std::vector<GolombParams> params;  // per channel
    RawBitWriter w;
    int run_index = 0;

    void reserve_row(int samples) { w.reserve(std::size_t(samples) * 8 + 64); }

    void residual(int channel, int, const ContextStats& s, int errval) {
        const int k = golomb_k(s);
        const std::uint32_t m = map_errval(errval, k, s);
        const GolombParams& p = params[std::size_t(channel)];
        const std::uint32_t q = m >> k;
        if (q < std::uint32_t(p.limit - p.qbpp - 1)) {
            w.put(1, int(q) + 1);  // q zeros, then a one
            w.put(m & ((1u << k) - 1), k);
        } else {
            w.put(1, p.limit - p.qbpp);
            w.put(m - 1, p.qbpp);
        }
    }
    // A.7.1.2; `max` is the number of pixels left in the row (run to the end: length == max).
    void run(int length, int max) {
        int left = length;
        while (left >= (1 << kRunJ[std::size_t(run_index)])) {
            w.put(1, 1);
            left -= 1 << kRunJ[std::size_t(run_index)];
            if (run_index < 31) ++run_index;
        }
        if (length == max) {
            if (left > 0) w.put(1, 1);
            return;
        }
        w.put(0, 1);
        w.put(std::uint32_t(left), kRunJ[std::size_t(run_index)]);
        if (run_index > 0) --run_index;
    }
};

struct GolombReader {
    std::vector<GolombParams> params;
    BitReader r;
    int run_index = 0;
    bool bad = false;

    int residual(int channel, int, const ContextStats& s) {
        const int k = golomb_k(s);
        const GolombParams& p = params[std::size_t(channel)];
        const int max_q = p.limit - p.qbpp - 1;
        int q = 0;
        while (r.get(1) == 0) {
            if (++q > max_q) {
                bad = true;
                return 0;
            }
        }
        std::uint32_t m;
        if (q < max_q) {
            m = (std::uint32_t(q) << k) | (k ? r.get(k) : 0);
        } else {
            m = r.get(p.qbpp) + 1;
        }
        if (r.overrun()) bad = true;
        return unmap_errval(m, k, s);
    }
    int run(int max) {
        int length = 0;
        while (true) {
            if (r.overrun()) {
                bad = true;
                return max;
            }
            if (r.get(1) == 1) {
                const int chunk = 1 << kRunJ[std::size_t(run_index)];
                if (length + chunk > max) return max;  // the end-of-row mark for a remainder
                length += chunk;
                if (run_index < 31) ++run_index;
                if (length == max) return max;
            } else {
                length += int(r.get(kRunJ[std::size_t(run_index)]));
                if (run_index > 0) --run_index;
                if (length >= max) bad = true;
                return std::min(length, max - 1);
            }
        }
    }
};

}  // namespace imgtool::codec::ctx
