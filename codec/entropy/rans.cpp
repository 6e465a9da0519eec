// Static rANS (rans.hpp): frequency normalisation, the compact table form, the stream's framing.
#include "codec/entropy/rans.hpp"

#include <algorithm>
#include <bit>
#include <numeric>
#include <string>

namespace imgtool::codec {

std::vector<std::uint16_t> rans_normalize(std::span<const std::uint64_t> counts) {
    const std::size_t n = counts.size();
    std::vector<std::uint16_t> f(n, 0);
    if (n == 0) return f;
    const std::uint64_t total = std::accumulate(counts.begin(), counts.end(), std::uint64_t{0});
    if (total == 0) {
        f[0] = static_cast<std::uint16_t>(kRansTotal);
        return f;
    }
    // Proportional shares, at least 1 for every used symbol.
    std::int64_t sum = 0;
    for (std::size_t s = 0; s < n; ++s) {
        if (counts[s] == 0) continue;
        // Double precision is exact enough here and the same on every IEEE machine.
        const auto share = static_cast<std::int64_t>(double(counts[s]) * kRansTotal / double(total) + 0.5);
        f[s] = static_cast<std::uint16_t>(std::max<std::int64_t>(1, share));
        sum += f[s];
    }
    // Fix the sum: take from or give to the symbols where a unit of frequency costs least,
    // i.e. the largest ones (deterministic: largest frequency first, ties by index).
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f[a] > f[b]; });
    std::int64_t diff = std::int64_t(kRansTotal) - sum;
    while (diff != 0) {
        bool changed = false;
        for (std::size_t s : order) {
            if (diff == 0) break;
            if (diff > 0) {
                if (f[s] == 0) continue;
                ++f[s];
                --diff;
                changed = true;
            } else if (f[s] > 1) {
                --f[s];
                ++diff;
                changed = true;
            }
        }
        if (!changed) break;  // cannot happen: more used symbols than kRansTotal is excluded
    }
    return f;
}

namespace {

void put_gamma(BitWriter& w, std::uint32_t v) {  // v ≥ 1
    const int n = std::bit_width(v);
    w.put(0, n - 1);
    w.put(v, n);
}

Result<std::uint32_t> get_gamma(BitReader& r) {
    int zeros = 0;
    while (r.get(1) == 0) {
        if (++zeros > 16 || r.overrun()) return make_error(ErrorKind::corrupt_data, "rans: bad frequency code");
    }
    std::uint32_t v = 1;
    if (zeros > 0) v = (1u << zeros) | r.get(zeros);
    return v;
}

}  // namespace

void write_rans_frequencies(BitWriter& w, std::span<const std::uint16_t> freqs) {
    std::size_t used = freqs.size();
    while (used > 1 && freqs[used - 1] == 0) --used;
    w.put(used - 1, 6);
    std::uint32_t sum = 0;
    for (std::size_t s = 0; s + 1 < used; ++s) {
        put_gamma(w, std::uint32_t(freqs[s]) + 1);
        sum += freqs[s];
    }
    (void)sum;  // the last frequency is kRansTotal − sum
}

Result<std::vector<std::uint16_t>> read_rans_frequencies(BitReader& r, std::size_t alphabet) {
    const std::size_t used = std::size_t(r.get(6)) + 1;
    if (used > alphabet) return make_error(ErrorKind::corrupt_data, "rans: frequency table beyond the alphabet");
    std::vector<std::uint16_t> f(alphabet, 0);
    std::uint32_t sum = 0;
    for (std::size_t s = 0; s + 1 < used; ++s) {
        auto g = get_gamma(r);
        if (!g) return g.error();
        sum += *g - 1;
        if (sum >= kRansTotal) return make_error(ErrorKind::corrupt_data, "rans: frequencies exceed the total");
        f[s] = static_cast<std::uint16_t>(*g - 1);
    }
    f[used - 1] = static_cast<std::uint16_t>(kRansTotal - sum);
    if (r.overrun()) return make_error(ErrorKind::corrupt_data, "rans: frequency table truncated");
    return f;
}

Result<RansTable> RansTable::from_frequencies(std::span<const std::uint16_t> freqs, bool for_decoding) {
    if (freqs.size() > kRansMaxAlphabet) return make_error(ErrorKind::invalid_argument, "rans: alphabet too large");
    RansTable t;
    std::uint32_t c = 0;
    for (std::size_t s = 0; s < freqs.size(); ++s) {
        t.freq[s] = freqs[s];
        t.cum[s] = static_cast<std::uint16_t>(c);
        t.inverse[s] = freqs[s] ? 1.0 / double(freqs[s]) : 0.0;
        c += freqs[s];
        if (c > kRansTotal) break;
    }
    if (c != kRansTotal) return make_error(ErrorKind::invalid_argument, "rans: frequencies do not sum to the total");
    if (for_decoding) {
        t.symbol_of_slot.resize(kRansTotal);
        for (std::size_t s = 0; s < freqs.size(); ++s) {
            t.freq_cum[s] = std::uint32_t(freqs[s]) | std::uint32_t(t.cum[s]) << 16;
            std::fill_n(t.symbol_of_slot.begin() + t.cum[s], freqs[s], static_cast<std::uint8_t>(s));
        }
        t.slots.resize(kRansTotal);
        for (std::size_t s = 0; s < freqs.size(); ++s) {
            for (std::uint32_t k = 0; k < freqs[s]; ++k) {
                t.slots[t.cum[s] + k] = std::uint32_t(s) | (std::uint32_t(freqs[s]) - 1) << 8 | k << 20;
            }
        }
    }
    return t;
}

void RansEncoder::put_reversed(std::span<const std::uint8_t> symbols, std::span<const std::uint8_t> contexts,
                               std::span<const RansTable* const> table_of_context,
                               std::span<const std::uint8_t> state_of_context) {
    const std::size_t n = std::min(symbols.size(), contexts.size());
    reserve(n);
    std::uint32_t x[kRansMaxStates];
    for (int k = 0; k < kRansMaxStates; ++k) x[k] = x_[std::size_t(k)];
    std::uint16_t* words = words_.data();
    std::size_t used = used_;
    for (std::size_t i = n; i-- > 0;) {
        const std::size_t context = contexts[i];
        const RansTable& table = *table_of_context[context];
        const unsigned sym = symbols[i];
        const unsigned k = state_of_context[context];
        // put()'s arithmetic (the same bytes), the state in a local array.
        const std::uint32_t f = table.freq[sym];
        std::uint32_t xk = x[k];
        const std::uint32_t move = std::uint32_t(std::uint64_t{xk} >= (std::uint64_t{kRansLow >> kRansProbBits} << 16) * f);
        words[used] = static_cast<std::uint16_t>(xk & 0xFFFF);
        used += move;
        xk >>= 16 & (0u - move);
        const auto q = static_cast<std::uint32_t>(double(xk) * table.inverse[sym] + 0x1p-20);
        x[k] = (q << kRansProbBits) + (xk - q * f) + table.cum[sym];
    }
    used_ = used;
    for (int k = 0; k < kRansMaxStates; ++k) x_[std::size_t(k)] = x[k];
}

std::vector<std::uint8_t> RansEncoder::finish() const {
    std::vector<std::uint8_t> out;
    out.reserve(4 * std::size_t(states_) + 2 * used_);
    for (int k = 0; k < states_; ++k) {
        for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::uint8_t>(x_[std::size_t(k)] >> (8 * b)));
    }
    for (std::size_t i = used_; i-- > 0;) {
        out.push_back(static_cast<std::uint8_t>(words_[i] & 0xFF));
        out.push_back(static_cast<std::uint8_t>(words_[i] >> 8));
    }
    return out;
}

Result<RansDecoder> RansDecoder::open(std::span<const std::uint8_t> stream, int states,
                                     std::vector<std::uint8_t>& storage) {
    if (states < 1 || states > kRansMaxStates) return make_error(ErrorKind::corrupt_data, "rans: bad state count");
    if (stream.size() < 4 * std::size_t(states)) {
        return make_error(ErrorKind::corrupt_data, "rans: stream shorter than its states");
    }
    RansDecoder d;
    storage.assign(stream.begin(), stream.end());
    storage.resize(stream.size() + 8, 0);
    d.data_ = storage.data();
    d.size_ = stream.size();
    d.states_ = states;
    for (int k = 0; k < states; ++k) {
        std::uint32_t x = 0;
        for (int b = 0; b < 4; ++b) x |= std::uint32_t(stream[std::size_t(4 * k + b)]) << (8 * b);
        if (x < kRansLow) return make_error(ErrorKind::corrupt_data, "rans: state out of range");
        d.x_[std::size_t(k)] = x;  // widened
    }
    d.pos_ = 4 * std::size_t(states);
    return d;
}

Status RansDecoder::finish(const char* what) const {
    if (pos_ > size_) {
        return make_error(ErrorKind::corrupt_data, std::string(what) + ": coded stream truncated");
    }
    if (pos_ != size_) {
        return make_error(ErrorKind::corrupt_data, std::string(what) + ": " + std::to_string(size_ - pos_) +
                                                       " bytes after the coded symbols");
    }
    for (int k = 0; k < states_; ++k) {
        if (x_[std::size_t(k)] != kRansLow) {
            return make_error(ErrorKind::corrupt_data, std::string(what) + ": coded stream damaged (final state)");
        }
    }
    return {};
}

}  // namespace imgtool::codec
