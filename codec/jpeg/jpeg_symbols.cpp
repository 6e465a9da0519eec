// Block-level SIMD helpers: the encoder's per-coefficient Huffman symbol data
// (detail/jpeg_bit_sink.hpp block_symbols) and the zigzag nonzero masks (detail/jpeg_block_mask.hpp).
#include <immintrin.h>

#include "codec/jpeg/detail/jpeg_bit_sink.hpp"
#include "codec/jpeg/detail/jpeg_block_mask.hpp"
#include "codec/jpeg/jpeg_tables.hpp"

namespace imgtool::codec::jpeg {

void block_symbols_scalar(const std::int16_t* coef, std::uint16_t* sym) {
    for (int i = 0; i < 64; ++i) {
        const int v = coef[i];
        const int s = magnitude_bits(v);
        sym[i] = static_cast<std::uint16_t>(((std::uint32_t(v < 0 ? v - 1 : v) & ((1u << s) - 1)) << 4) | std::uint32_t(s));
    }
}

// 16 coefficients per register: the bit count of |v| from two nibble-table shuffles per byte,
// the value mask (2^SSSS − 1) from two byte-table shuffles, v − 1 for negatives as v + (v >> 15).
__attribute__((target("avx2"))) void block_symbols_avx2(const std::int16_t* coef, std::uint16_t* sym) {
    const __m256i nib = _mm256_setr_epi8(0, 1, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4,
                                         0, 1, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4);
    const __m256i nib4 = _mm256_setr_epi8(0, 5, 6, 6, 7, 7, 7, 7, 8, 8, 8, 8, 8, 8, 8, 8,
                                          0, 5, 6, 6, 7, 7, 7, 7, 8, 8, 8, 8, 8, 8, 8, 8);
    const __m256i mlo = _mm256_setr_epi8(0, 1, 3, 7, 15, 31, 63, 127, -1, -1, -1, -1, -1, -1, -1, -1,
                                         0, 1, 3, 7, 15, 31, 63, 127, -1, -1, -1, -1, -1, -1, -1, -1);
    const __m256i mhi = _mm256_setr_epi8(0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 3, 7, 15, 31, 63, 127,
                                         0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 3, 7, 15, 31, 63, 127);
    const __m256i low4 = _mm256_set1_epi8(15), lowbyte = _mm256_set1_epi16(0xFF);
    for (int i = 0; i < 64; i += 16) {
        const __m256i x = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(coef + i));
        const __m256i a = _mm256_abs_epi16(x);
        // Bits of each byte: max(bits(low nibble), 4 + bits(high nibble) if nonzero).
        const __m256i n8 = _mm256_max_epu8(_mm256_shuffle_epi8(nib, _mm256_and_si256(a, low4)),
                                           _mm256_shuffle_epi8(nib4, _mm256_and_si256(_mm256_srli_epi16(a, 4), low4)));
        // Per 16-bit lane: the high byte's count + 8 when the high byte is nonzero, else the low one's.
        const __m256i nlo = _mm256_and_si256(n8, lowbyte);
        const __m256i nhi = _mm256_srli_epi16(n8, 8);
        const __m256i hi_set = _mm256_cmpgt_epi16(nhi, _mm256_setzero_si256());
        const __m256i n = _mm256_blendv_epi8(nlo, _mm256_add_epi16(nhi, _mm256_set1_epi16(8)), hi_set);
        const __m256i mask = _mm256_or_si256(_mm256_shuffle_epi8(mlo, n), _mm256_slli_epi16(_mm256_shuffle_epi8(mhi, n), 8));
        const __m256i bits = _mm256_and_si256(_mm256_add_epi16(x, _mm256_srai_epi16(x, 15)), mask);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(sym + i), _mm256_or_si256(_mm256_slli_epi16(bits, 4), n));
    }
}

void block_symbols(const std::int16_t* coef, std::uint16_t* sym) {
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2) {
        block_symbols_avx2(coef, sym);
    } else {
        block_symbols_scalar(coef, sym);
    }
}

namespace {

// Bit k set when coefficient k of the zigzag sequence of a natural-order block is nonzero. With
// SSSE3: 0/FF flags per coefficient (SSE2 compare and pack, natural order, 4 × 16 bytes), then
// the zigzag permutation of the 64 flags as 16 byte shuffles (output chunk j gathers from each
// source chunk i the bytes that fall in it), then the sign bits.
struct ZigzagShuffles {
    alignas(16) std::int8_t m[4][4][16];
    ZigzagShuffles() {
        for (int j = 0; j < 4; ++j) {
            for (int i = 0; i < 4; ++i) {
                for (int p = 0; p < 16; ++p) {
                    const int src = kZigzag[std::size_t(16 * j + p)];
                    m[j][i][p] = static_cast<std::int8_t>(src / 16 == i ? src % 16 : -1);
                }
            }
        }
    }
};
const ZigzagShuffles kZigzagShuffles;

__attribute__((target("ssse3"))) std::uint64_t zigzag_nonzero_mask_ssse3(const std::int16_t* v) {
    const auto* p = reinterpret_cast<const __m128i*>(v);
    const __m128i zero = _mm_setzero_si128();
    __m128i flags[4];
    for (int i = 0; i < 4; ++i) {
        flags[i] = _mm_packs_epi16(_mm_cmpeq_epi16(_mm_loadu_si128(p + 2 * i), zero),
                                   _mm_cmpeq_epi16(_mm_loadu_si128(p + 2 * i + 1), zero));
    }
    std::uint64_t zeros = 0;
    for (int j = 0; j < 4; ++j) {
        __m128i out = _mm_setzero_si128();
        for (int i = 0; i < 4; ++i) {
            out = _mm_or_si128(out, _mm_shuffle_epi8(flags[i], _mm_load_si128(reinterpret_cast<const __m128i*>(kZigzagShuffles.m[j][i]))));
        }
        zeros |= std::uint64_t(std::uint32_t(_mm_movemask_epi8(out))) << (16 * j);
    }
    return ~zeros;
}

}  // namespace

std::uint64_t zigzag_nonzero_mask_scalar(const std::int16_t* v) {
    std::uint64_t mask = 0;
    for (int k = 0; k < 64; ++k) mask |= std::uint64_t(v[kZigzag[std::size_t(k)]] != 0) << k;
    return mask;
}

namespace {

__attribute__((target("popcnt"))) std::uint64_t count_bits_popcnt(const std::uint64_t* m, std::size_t n) {
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < n; ++i) total += std::uint64_t(__builtin_popcountll(m[i]));
    return total;
}

std::uint64_t count_bits_generic(const std::uint64_t* m, std::size_t n) {
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < n; ++i) total += std::uint64_t(__builtin_popcountll(m[i]));
    return total;
}

}  // namespace

std::uint64_t count_bits(const std::uint64_t* masks, std::size_t n) {
    static const bool popcnt = __builtin_cpu_supports("popcnt");
    return popcnt ? count_bits_popcnt(masks, n) : count_bits_generic(masks, n);
}

std::uint64_t zigzag_nonzero_mask(const std::int16_t* v) {
    static const bool ssse3 = __builtin_cpu_supports("ssse3");
    return ssse3 ? zigzag_nonzero_mask_ssse3(v) : zigzag_nonzero_mask_scalar(v);
}

}  // namespace imgtool::codec::jpeg
