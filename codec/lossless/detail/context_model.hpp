// Internal to the context coder (codec/lossless/context_coder.hpp): the per-sample modelling
// that encoder and decoder share — gradient quantisation and context index (T.87 A.3), the
// bias-corrected MED prediction (A.4), the context statistics and their update (A.6), the
// Golomb parameter (A.5.1), the activity classes and the hybrid-integer tokens of the ANS mode.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

namespace imgtool::codec::ctx {

inline constexpr int kContexts = 365;     // (9^3 + 1) / 2 after sign merging (A.3.4)
inline constexpr int kReset = 64;         // RESET, A.2.1
inline constexpr int kMinC = -128, kMaxC = 127;
inline constexpr int kActivityClasses = 24;
inline constexpr unsigned kTokens = 48;   // hybrid tokens of values < 2^20

// Minimum and maximum by masks: GCC compiles the pair std::min(a, b), std::max(a, b) into a
// branch (a > b swaps), which the data decides half the time.
[[gnu::always_inline]] inline int min_bf(int x, int y) { return y ^ ((x ^ y) & -int(x < y)); }
[[gnu::always_inline]] inline int max_bf(int x, int y) { return y ^ ((x ^ y) & -int(x > y)); }

// T.87 C.2.4.1.1.1, default thresholds for NEAR = 0 from MAXVAL ≥ 128 (the planes here have
// MAXVAL 255 or 65535).
struct Thresholds {
    int t1, t2, t3;
};
inline Thresholds default_thresholds(int maxval) {
    const int factor = (std::min(maxval, 4095) + 128) >> 8;
    const int t1 = std::clamp(factor * (3 - 2) + 2, 1, maxval);
    const int t2 = std::clamp(factor * (7 - 3) + 3, t1, maxval);
    const int t3 = std::clamp(factor * (21 - 4) + 4, t2, maxval);
    return {t1, t2, t3};
}

// |D| → 0..4 (A.3.3: 0 for D = 0, 1 below T1, 2 below T2, 3 below T3, 4 from T3 on), by a
// table over min(|D|, 1023) (T3 < 1023 for every MAXVAL ≤ 65535).
struct GradientQuantizer {
    std::array<std::int8_t, 1024> mag{};
    explicit GradientQuantizer(Thresholds t) {
        for (int d = 0; d < 1024; ++d) {
            mag[std::size_t(d)] = static_cast<std::int8_t>((d > 0) + (d >= t.t1) + (d >= t.t2) + (d >= t.t3));
        }
    }
    int operator()(int d) const {
        const int m = mag[std::size_t(std::min(d < 0 ? -d : d, 1023))];
        return d < 0 ? -m : m;
    }
};

// The context index 81·Q1 + 9·Q2 + Q3 as three table lookups (A.3.3–A.3.4 before the sign
// merge), over gradients clamped to ±1023 (T3 < 1023 for every MAXVAL).
struct ContextTables {
    std::array<std::int16_t, 2047> q81{}, q9{}, q1{};
    explicit ContextTables(int maxval) {
        const GradientQuantizer quantize(default_thresholds(maxval));
        for (int d = -1023; d <= 1023; ++d) {
            const int q = quantize(d);
            q81[std::size_t(d + 1023)] = static_cast<std::int16_t>(81 * q);
            q9[std::size_t(d + 1023)] = static_cast<std::int16_t>(9 * q);
            q1[std::size_t(d + 1023)] = static_cast<std::int16_t>(q);
        }
    }
    static std::size_t at(int d) { return std::size_t(std::clamp(d, -1023, 1023) + 1023); }
    int operator()(int d1, int d2, int d3) const { return q81[at(d1)] + q9[at(d2)] + q1[at(d3)]; }
};

// Q of one gradient (A.3.3) without a branch or a table: the sign times the thresholds reached.
[[gnu::always_inline]] inline int quantize_gradient(int d, const Thresholds& t) {
    const int m = std::abs(d);
    const int q = int(m > 0) + int(m >= t.t1) + int(m >= t.t2) + int(m >= t.t3);
    return d < 0 ? -q : q;
}

// The context statistics of one Q (A.2.1 initial values: A = max(2, (RANGE + 32) / 64),
// B = C = 0, N = 1).
struct ContextStats {
    std::int32_t a = 0, b = 0;
    std::int16_t c = 0, n = 1;
};

// A.6.1 and A.6.2 after coding Errval (sign-corrected, reduced) in context s. A (the sum of
// |Errval|) only serves the Golomb parameter: TrackA = false leaves it (the ANS back end).
template <bool TrackA = true>
[[gnu::always_inline]] inline void update_stats(ContextStats& s, int errval) {
    s.b += errval;
    if constexpr (TrackA) s.a += errval < 0 ? -errval : errval;
    if (s.n == kReset) [[unlikely]] {
        s.a >>= 1;
        s.b = s.b >= 0 ? s.b >> 1 : -((1 - s.b) >> 1);
        s.n = static_cast<std::int16_t>(s.n >> 1);
    }
    const int n = ++s.n;
    // A.6.2: low when B ≤ −N: B += N, C −= 1 (not below MIN_C), B = max(B, −N + 1);
    // high when B > 0: B −= N, C += 1 (not above MAX_C), B = min(B, 0). Whichever applies (or
    // neither, when −N < B ≤ 0), B ends in [1 − N, 0], so one clamp after the step does both
    // bounds; C moves by one within [MIN_C, MAX_C]. No branches: the data decides them about
    // half the time.
    const int b = s.b;
    const int step = int(b > 0) - int(b <= -n);  // +1 high, −1 low, 0 neither
    s.b = min_bf(max_bf(b - n * step, 1 - n), 0);
    s.c = static_cast<std::int16_t>(min_bf(max_bf(s.c + step, kMinC), kMaxC));
}

// A.5.1: the least k with N · 2^k ≥ A.
inline int golomb_k(const ContextStats& s) {
    int k = 0;
    while ((std::int32_t(s.n) << k) < s.a && k < 24) ++k;
    return k;
}

// MED (A.4.1).
inline int med(int a, int b, int c) {
    const int mx = std::max(a, b), mn = std::min(a, b);
    if (c >= mx) return mn;
    if (c <= mn) return mx;
    return a + b - c;
}

// Activity → class 0..15: classes of roughly equal width in log scale.
struct ActivityClasses {
    std::array<std::uint8_t, 4096> cls{};
    constexpr ActivityClasses() {
        constexpr int kUpper[kActivityClasses - 1] = {1, 2, 3, 4, 6, 8, 10, 12, 15, 18, 22, 26, 31, 37, 44, 53, 64, 78, 96, 120, 155, 210, 300};
        int k = 0;
        for (int v = 0; v < 4096; ++v) {
            while (k < kActivityClasses - 1 && v >= kUpper[k]) ++k;
            cls[std::size_t(v)] = static_cast<std::uint8_t>(k);
        }
    }
    constexpr int operator()(int activity) const { return cls[std::size_t(std::min(activity, 4095))]; }
};
inline constexpr ActivityClasses kActivity{};

// Hybrid-integer token of v < 2^20: v itself below 16; else exponent e = floor(log2 v) ≥ 4 and
// the bit below the leading one, token 16 + 2(e − 4) + that bit, and e − 1 raw bits.
struct HybridToken {
    unsigned token;
    int raw_bits;
    std::uint32_t raw;
};
inline HybridToken hybrid_token(std::uint32_t v) {
    // Branch-free (the choice below 16 is data-dependent): the small case selects its values by
    // a mask (GCC compiles the conditional expressions into a branch).
    const unsigned big = 0u - unsigned(v >= 16);
    const int e = std::bit_width(v | 16u) - 1;  // ≥ 4
    const unsigned m = (v >> (e - 1)) & 1u;
    const unsigned token = ((16u + 2u * unsigned(e - 4) + m) & big) | (v & ~big);
    return {token, int(unsigned(e - 1) & big), v & ((1u << (e - 1)) - 1) & big};
}
// The value of a token with its raw bits (raw < 2^raw_bits(token)): base(token) + raw, with
// base = token below 16, else (2 + m) · 2^(e − 1); by a 48-entry table, without a branch.
struct HybridDecodeTable {
    std::array<std::uint32_t, 64> base{};
    std::array<std::uint8_t, 64> bits{};
    constexpr HybridDecodeTable() {
        for (unsigned t = 0; t < 64; ++t) {
            if (t < 16) {
                base[t] = t, bits[t] = 0;
            } else {
                const unsigned e = 4 + (t - 16) / 2, m = (t - 16) & 1u;
                base[t] = e < 31 ? (2u + m) << (e - 1) : 0u, bits[t] = static_cast<std::uint8_t>(e - 1);
            }
        }
    }
};
inline constexpr HybridDecodeTable kHybridDecode{};
inline int hybrid_raw_bits(unsigned token) { return kHybridDecode.bits[token & 63u]; }
inline std::uint32_t hybrid_value(unsigned token, std::uint32_t raw) { return kHybridDecode.base[token & 63u] + raw; }

// T.87's run-length order J (A.7.1.1).
inline constexpr std::array<int, 32> kRunJ = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3,
                                              4, 4, 5, 5, 6, 6, 7, 7, 8, 9, 10, 11, 12, 13, 14, 15};

}  // namespace imgtool::codec::ctx
