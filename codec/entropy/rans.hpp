// Static (semi-adaptive) rANS: range asymmetric numeral systems with frequency tables measured
// per stream and transmitted, several interleaved states sharing one 16-bit word stream.
//
// J. Duda, "Asymmetric numeral systems: entropy coding combining speed of Huffman coding with
// compression rate of arithmetic coding", arXiv:1311.2540 (2013), section 3 (rANS); the
// interleaving of independent states in one stream and the word-wise renormalisation follow
// F. Giesen, "Interleaved entropy coders", arXiv:1402.3392 (2014).
//
// With total M = 2^kRansProbBits and symbol s of frequency f_s and cumulative frequency c_s:
//     encode:  x' = floor(x / f_s) · M + (x mod f_s) + c_s
//     decode:  slot = x mod M, s = the symbol with c_s ≤ slot < c_s + f_s,
//              x = f_s · floor(x / M) + slot − c_s
// The state lives in [L, L · 2^16) with L = 2^16: before encoding s the encoder moves the low
// 16 bits of x out while x ≥ (L / M) · 2^16 · f_s (at most once), and the decoder moves one word
// in whenever x < L. The encoder runs over the symbols backwards, so the decoder reads forward.
//
// Stream layout (rans_finish): the final states (u32 little-endian, state 0 first), then the
// 16-bit words (little-endian) in the order the decoder reads them. A decoder that has decoded
// exactly the encoded symbols is back at x = L in every state with every word consumed; the
// decoder checks both (RansDecoder::finish), so a damaged stream is reported, not just decoded
// to other symbols.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "codec/entropy/bit_io.hpp"
#include "color/core/error.hpp"

namespace imgtool::codec {

inline constexpr int kRansProbBits = 11;
inline constexpr std::uint32_t kRansTotal = 1u << kRansProbBits;
inline constexpr std::uint32_t kRansLow = 1u << 16;
inline constexpr int kRansMaxStates = 4;
inline constexpr std::size_t kRansMaxAlphabet = 64;

// Frequencies summing to kRansTotal from counts: every symbol with a nonzero count keeps a
// nonzero frequency, symbols with count 0 get 0; when no count is nonzero symbol 0 gets
// everything. Deterministic (ties by symbol index).
std::vector<std::uint16_t> rans_normalize(std::span<const std::uint64_t> counts);

// The compact form of a frequency table: the number of symbols up to the last used one (6 bits),
// then per symbol an Elias-gamma code of frequency + 1, with the last symbol's frequency implied
// by the total when that leaves it ≥ 1. read_rans_frequencies rejects tables whose sum is not
// kRansTotal or whose alphabet exceeds `alphabet`.
void write_rans_frequencies(BitWriter& w, std::span<const std::uint16_t> freqs);
Result<std::vector<std::uint16_t>> read_rans_frequencies(BitReader& r, std::size_t alphabet);

// One static distribution: frequencies and cumulative frequencies for the encoder and a slot
// table for the decoder (per slot: symbol | (frequency − 1) << 8 | (slot − cum) << 20).
struct RansTable {
    std::array<std::uint16_t, kRansMaxAlphabet> freq{}, cum{};
    std::array<double, kRansMaxAlphabet> inverse{};  // 1 / freq (0 for unused symbols)
    std::vector<std::uint32_t> slots;  // kRansTotal entries (filled for decoding)
    // The compact decoding form (filled for decoding): the symbol of every slot, one byte each,
    // and per symbol frequency | cumulative frequency << 16; a quarter of `slots`' cache lines.
    std::vector<std::uint8_t> symbol_of_slot;
    std::array<std::uint32_t, kRansMaxAlphabet> freq_cum{};

    // invalid_argument unless the frequencies sum to kRansTotal (alphabet ≤ kRansMaxAlphabet).
    static Result<RansTable> from_frequencies(std::span<const std::uint16_t> freqs, bool for_decoding);
};

class RansEncoder {
public:
    explicit RansEncoder(int states) : states_(states) { x_.fill(kRansLow); }

    // Room for n more symbols (each moves at most one word out); put() grows the buffer itself
    // when needed, this only saves the growing.
    void reserve(std::size_t n) {
        if (words_.size() < used_ + n) words_.resize(used_ + n);
    }

    // Codes symbol s of `table` on state k; call in the reverse of the decoding order.
    void put(int k, const RansTable& table, unsigned s) {
        const std::uint32_t f = table.freq[s];
        std::uint32_t x = x_[std::size_t(k)];
        if (used_ == words_.size()) [[unlikely]] words_.resize(2 * used_ + 64);
        // The word is stored always and kept when the state must shrink (a mask, not a branch:
        // the data decides it about one symbol in five). 64-bit compare: f may be M.
        const std::uint32_t move = std::uint32_t(std::uint64_t{x} >= (std::uint64_t{kRansLow >> kRansProbBits} << 16) * f);
        words_[used_] = static_cast<std::uint16_t>(x & 0xFFFF);
        used_ += move;
        x >>= 16 & (0u - move);
        // floor(x / f) by the reciprocal: x < 2^32 and f ≤ 2^11, so x · (1/f) in double is within
        // 2^-21 of x / f, whose fraction is 0 or lies in [1/f, 1 − 1/f]; adding 2^-20 makes the
        // truncation exact (and the same on every IEEE-754 machine).
        const auto q = static_cast<std::uint32_t>(double(x) * table.inverse[s] + 0x1p-20);
        x_[std::size_t(k)] = (q << kRansProbBits) + (x - q * f) + table.cum[s];
    }

    // put(state_of_context[k], *table_of_context[k], symbols[i]) with k = contexts[i] for
    // i = n − 1 down to 0 (n = symbols.size() = contexts.size()), in one loop over local state.
    void put_reversed(std::span<const std::uint8_t> symbols, std::span<const std::uint8_t> contexts,
                      std::span<const RansTable* const> table_of_context, std::span<const std::uint8_t> state_of_context);

    // The stream (layout at the top of the file).
    std::vector<std::uint8_t> finish() const;

private:
    int states_;
    std::array<std::uint32_t, kRansMaxStates> x_{};
    std::vector<std::uint16_t> words_;  // in encoding order, i.e. reversed (the first used_)
    std::size_t used_ = 0;
};

class RansDecoder {
public:
    // corrupt_data when the stream is too short for its states or a state is out of range.
    // The decoder reads a copy of the stream in `storage` (the stream and 8 zero bytes), which
    // the caller keeps alive; the decoder itself is a few pointers and integers, trivially
    // copyable, so that a decoding loop can keep a local copy in registers.
    static Result<RansDecoder> open(std::span<const std::uint8_t> stream, int states,
                                    std::vector<std::uint8_t>& storage);

    // The next symbol of state k under `table` (an exhausted stream supplies zero words and is
    // reported by finish()).
    unsigned get(int k, const RansTable& table) { return get(k, table.slots.data()); }
    // The same with the table's slot entries given directly (kRansTotal of them).
    unsigned get(int k, const std::uint32_t* slots) {
        auto x = static_cast<std::uint32_t>(x_[std::size_t(k)]);
        const std::uint32_t e = slots[x & (kRansTotal - 1)];
        x_[std::size_t(k)] = renormalize(((e >> 8 & 0xFFF) + 1) * (x >> kRansProbBits) + (e >> 20));
        return e & 0xFF;
    }

    // The same with the compact form (RansTable::symbol_of_slot, freq_cum).
    unsigned get(int k, const std::uint8_t* symbol_of_slot, const std::uint32_t* freq_cum) {
        auto x = static_cast<std::uint32_t>(x_[std::size_t(k)]);
        const std::uint32_t slot = x & (kRansTotal - 1);
        const unsigned s = symbol_of_slot[slot];
        const std::uint32_t e = freq_cum[s];
        x_[std::size_t(k)] = renormalize((e & 0xFFFF) * (x >> kRansProbBits) + slot - (e >> 16));
        return s;
    }

    // corrupt_data "<what>: ..." unless every word was consumed and every state is back at L.
    Status finish(const char* what) const;

private:
    // Renormalisation without a data-dependent branch: the word at min(pos, size) is always
    // readable (the copy is padded with zeros), and pos only advances when it is taken.
    std::uint32_t renormalize(std::uint32_t x) {
        // (Masks, not a conditional: compilers turn `take ? … : x` into a branch, and whether a
        // word is taken is data, about one symbol in five.)
        const std::uint32_t take = std::uint32_t(x < kRansLow), mask = 0u - take;
        const std::size_t at = pos_ < size_ ? pos_ : size_;
        const std::uint32_t w = std::uint32_t(data_[at]) | std::uint32_t(data_[at + 1]) << 8;
        pos_ += 2 * std::size_t(take);
        return (x << (16 & mask)) | (w & mask);
    }

    const std::uint8_t* data_ = nullptr;  // the stream and 8 zero bytes (the caller's storage)
    std::size_t size_ = 0, pos_ = 0;
    int states_ = 1;
    // 64-bit storage (the values stay below 2^32): a uint32 array may alias the int32 samples a
    // caller stores between symbols, which would force a reload and store of every state.
    std::array<std::uint64_t, kRansMaxStates> x_{};
};

}  // namespace imgtool::codec
