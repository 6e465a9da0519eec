// JFIF colour conversion and chroma resampling; see jpeg_color.hpp.
#include "codec/jpeg/detail/jpeg_color.hpp"

#include <algorithm>
#include <array>

#include <immintrin.h>

namespace imgtool::codec::jpeg {

namespace {

constexpr int kScaleBits = 16;
constexpr std::int32_t kHalf = std::int32_t{1} << (kScaleBits - 1);
constexpr std::int32_t fix(double x) { return static_cast<std::int32_t>(x * (1 << kScaleBits) + 0.5); }

struct DecodeTables {
    std::array<std::int32_t, 256> cr_r, cb_b, cr_g, cb_g;
};

DecodeTables make_decode_tables() {
    DecodeTables t{};
    for (int i = 0; i < 256; ++i) {
        const std::int32_t x = i - 128;
        t.cr_r[i] = (fix(1.40200) * x + kHalf) >> kScaleBits;
        t.cb_b[i] = (fix(1.77200) * x + kHalf) >> kScaleBits;
        t.cr_g[i] = -fix(0.71414) * x;
        t.cb_g[i] = -fix(0.34414) * x + kHalf;
    }
    return t;
}

const DecodeTables kDecode = make_decode_tables();

inline std::uint8_t clamp255(std::int32_t v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }

}  // namespace

namespace {

// The row loops are written so that the compiler vectorizes them; each is compiled twice, for
// the baseline x86-64 target and with AVX2 (runtime dispatch by __builtin_cpu_supports).
[[gnu::always_inline]] inline void rgb_to_ycbcr_body(const std::uint8_t* rgb, int width,
                                                     std::uint8_t* y, std::uint8_t* cb,
                                                     std::uint8_t* cr) {
    constexpr std::int32_t kOffset = 128 << kScaleBits;
    for (int i = 0; i < width; ++i) {
        const std::int32_t r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
        y[i] = static_cast<std::uint8_t>(
            (fix(0.29900) * r + fix(0.58700) * g + fix(0.11400) * b + kHalf) >> kScaleBits);
        // libjpeg uses ONE_HALF - 1 here so that the maximum stays 255.
        cb[i] = static_cast<std::uint8_t>(
            (-fix(0.16874) * r - fix(0.33126) * g + fix(0.50000) * b + kOffset + kHalf - 1) >>
            kScaleBits);
        cr[i] = static_cast<std::uint8_t>(
            (fix(0.50000) * r - fix(0.41869) * g - fix(0.08131) * b + kOffset + kHalf - 1) >>
            kScaleBits);
    }
}

// The table entries of jdcolor.c are these same expressions, evaluated here directly.
[[gnu::always_inline]] inline void ycbcr_to_rgb_body(const std::uint8_t* y, const std::uint8_t* cb,
                                                     const std::uint8_t* cr, int width,
                                                     std::uint8_t* rgb) {
    for (int i = 0; i < width; ++i) {
        const std::int32_t l = y[i], u = cb[i] - 128, v = cr[i] - 128;
        const std::int32_t r = l + ((fix(1.40200) * v + kHalf) >> kScaleBits);
        const std::int32_t g = l + ((-fix(0.34414) * u + kHalf - fix(0.71414) * v) >> kScaleBits);
        const std::int32_t b = l + ((fix(1.77200) * u + kHalf) >> kScaleBits);
        rgb[3 * i] = clamp255(r);
        rgb[3 * i + 1] = clamp255(g);
        rgb[3 * i + 2] = clamp255(b);
    }
}

#define IMGTOOL_AVX2_INLINE __attribute__((target("avx2"), always_inline)) inline

// 16 lanes of int16 to 16 bytes, saturated to 0..255.
IMGTOOL_AVX2_INLINE __m128i avx2_to_u8(__m256i v16) {
    return _mm_packus_epi16(_mm256_castsi256_si128(v16), _mm256_extracti128_si256(v16, 1));
}

// (a·k_lo + b·k_hi + bias) >> 16 for the pairs (a, b) of 16 lanes, back in 16-bit lanes.
IMGTOOL_AVX2_INLINE __m256i avx2_madd16(__m256i a, __m256i b, __m256i k, __m256i bias) {
    const __m256i lo = _mm256_srai_epi32(_mm256_add_epi32(_mm256_madd_epi16(_mm256_unpacklo_epi16(a, b), k), bias), 16);
    const __m256i hi = _mm256_srai_epi32(_mm256_add_epi32(_mm256_madd_epi16(_mm256_unpackhi_epi16(a, b), k), bias), 16);
    return _mm256_packs_epi32(lo, hi);
}

template <bool Hi>
IMGTOOL_AVX2_INLINE __m256i avx2_unpack16(__m256i a, __m256i b) {
    return Hi ? _mm256_unpackhi_epi16(a, b) : _mm256_unpacklo_epi16(a, b);
}

// Y, Cb, Cr of 8 of the 16 pixels (the low or high half of each 128-bit lane) in 32-bit lanes.
template <bool Hi>
IMGTOOL_AVX2_INLINE void avx2_ycc_half(__m256i r, __m256i g, __m256i b, __m256i out[3]) {
    // 38470 = 2·19235 split over the (R, G) and (G, B) pairs; 2^15·B and 2^15·R as shifts.
    const __m256i k_y_rg = _mm256_set1_epi32(int(19235u << 16 | 19595u));
    const __m256i k_y_gb = _mm256_set1_epi32(int(7471u << 16 | 19235u));
    const __m256i k_cb_rg = _mm256_set1_epi32(int(std::uint32_t(std::uint16_t(-21709)) << 16 | std::uint16_t(-11059)));
    const __m256i k_cr_gb = _mm256_set1_epi32(int(std::uint32_t(std::uint16_t(-5329)) << 16 | std::uint16_t(-27439)));
    const __m256i y_bias = _mm256_set1_epi32(1 << 15);
    const __m256i c_bias = _mm256_set1_epi32((128 << 16) + (1 << 15) - 1);
    // 2^15·B and 2^15·R as 2·(16384·B) from the (G, B) pair and 2·(16384·R) from the (R, G)
    // pair: a multiply (ports 0/1) instead of one more unpack (the shuffle port).
    const __m256i k_b = _mm256_set1_epi32(int(16384u << 16)), k_r = _mm256_set1_epi32(16384);
    const __m256i rg = avx2_unpack16<Hi>(r, g), gb = avx2_unpack16<Hi>(g, b);
    const __m256i yy = _mm256_add_epi32(_mm256_add_epi32(_mm256_madd_epi16(rg, k_y_rg), _mm256_madd_epi16(gb, k_y_gb)), y_bias);
    const __m256i b15 = _mm256_slli_epi32(_mm256_madd_epi16(gb, k_b), 1);
    const __m256i r15 = _mm256_slli_epi32(_mm256_madd_epi16(rg, k_r), 1);
    const __m256i cbv = _mm256_add_epi32(_mm256_madd_epi16(rg, k_cb_rg), _mm256_add_epi32(b15, c_bias));
    const __m256i crv = _mm256_add_epi32(_mm256_madd_epi16(gb, k_cr_gb), _mm256_add_epi32(r15, c_bias));
    out[0] = _mm256_srai_epi32(yy, 16);
    out[1] = _mm256_srai_epi32(cbv, 16);
    out[2] = _mm256_srai_epi32(crv, 16);
}

// pshufb masks that gather channel c of 16 packed RGB pixels from 16-byte chunk j of the 48:
// lane p takes byte 3p + c when it lies in chunk j.
struct DeinterleaveMasks {
    alignas(16) std::int8_t m[3][3][16];
    DeinterleaveMasks() {
        for (int c = 0; c < 3; ++c) {
            for (int j = 0; j < 3; ++j) {
                for (int p = 0; p < 16; ++p) {
                    const int src = 3 * p + c;
                    m[c][j][p] = static_cast<std::int8_t>(src / 16 == j ? src % 16 : -1);
                }
            }
        }
    }
};
const DeinterleaveMasks kDeinterleave;

// 16 pixels at a time, exact (the same integer sums as rgb_to_ycbcr_body): 16-bit products by
// _mm256_madd_epi16 on (R, G) / (G, B) pairs; the coefficients 0.587·2^16 = 38470 and
// 0.5·2^16 = 32768 do not fit a signed 16-bit factor: the first is split over both pairs
// (2·19235), the second taken as a shift by 15:
//   Y  = (19595 R + 19235 G + 19235 G + 7471 B + 2^15) >> 16   (pairs (R, G) and (G, B))
//   Cb = (−11059 R − 21709 G + 2^15 B + 128·2^16 + 2^15 − 1) >> 16
//   Cr = (2^15 R − 27439 G − 5329 B + 128·2^16 + 2^15 − 1) >> 16
__attribute__((target("avx2"))) void rgb_to_ycbcr_avx2(const std::uint8_t* rgb, int width,
                                                       std::uint8_t* y, std::uint8_t* cb,
                                                       std::uint8_t* cr) {
    auto mask = [&](int c, int j) { return _mm_load_si128(reinterpret_cast<const __m128i*>(kDeinterleave.m[c][j])); };
    int i = 0;
    // 32 pixels: register j holds 16-byte chunk j of pixels 0..15 in its low lane and of pixels
    // 16..31 in its high lane, so the in-lane shuffles gather each channel with pixels 0..15 |
    // 16..31; the zero extension by unpacking puts pixels 0..7 | 16..23 and 8..15 | 24..31 in
    // 16-bit lanes, and the saturating packs restore the order.
    for (; i + 32 <= width; i += 32) {
        const std::uint8_t* p = rgb + 3 * i;
        __m256i in[3];
        for (int j = 0; j < 3; ++j) {
            in[j] = _mm256_inserti128_si256(
                _mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * j))),
                _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 48 + 16 * j)), 1);
        }
        __m256i lo16[3], hi16[3];
        const __m256i zero = _mm256_setzero_si256();
        for (int c = 0; c < 3; ++c) {
            const __m256i m0 = _mm256_broadcastsi128_si256(mask(c, 0));
            const __m256i m1 = _mm256_broadcastsi128_si256(mask(c, 1));
            const __m256i m2 = _mm256_broadcastsi128_si256(mask(c, 2));
            const __m256i ch = _mm256_or_si256(_mm256_or_si256(_mm256_shuffle_epi8(in[0], m0), _mm256_shuffle_epi8(in[1], m1)),
                                               _mm256_shuffle_epi8(in[2], m2));
            lo16[c] = _mm256_unpacklo_epi8(ch, zero);
            hi16[c] = _mm256_unpackhi_epi8(ch, zero);
        }
        __m256i a[3], b[3], out16[2][3];
        avx2_ycc_half<false>(lo16[0], lo16[1], lo16[2], a);
        avx2_ycc_half<true>(lo16[0], lo16[1], lo16[2], b);
        for (int c = 0; c < 3; ++c) out16[0][c] = _mm256_packs_epi32(a[c], b[c]);
        avx2_ycc_half<false>(hi16[0], hi16[1], hi16[2], a);
        avx2_ycc_half<true>(hi16[0], hi16[1], hi16[2], b);
        for (int c = 0; c < 3; ++c) out16[1][c] = _mm256_packs_epi32(a[c], b[c]);
        std::uint8_t* dst[3] = {y + i, cb + i, cr + i};
        for (int c = 0; c < 3; ++c) {
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst[c]), _mm256_packus_epi16(out16[0][c], out16[1][c]));
        }
    }
    for (; i + 16 <= width; i += 16) {
        const __m128i in0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rgb + 3 * i));
        const __m128i in1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rgb + 3 * i + 16));
        const __m128i in2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rgb + 3 * i + 32));
        __m256i ch[3];
        for (int c = 0; c < 3; ++c) {
            const __m128i g = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(in0, mask(c, 0)), _mm_shuffle_epi8(in1, mask(c, 1))),
                                           _mm_shuffle_epi8(in2, mask(c, 2)));
            ch[c] = _mm256_cvtepu8_epi16(g);
        }
        __m256i lo[3], hi[3];
        avx2_ycc_half<false>(ch[0], ch[1], ch[2], lo);
        avx2_ycc_half<true>(ch[0], ch[1], ch[2], hi);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(y + i), avx2_to_u8(_mm256_packs_epi32(lo[0], hi[0])));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(cb + i), avx2_to_u8(_mm256_packs_epi32(lo[1], hi[1])));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(cr + i), avx2_to_u8(_mm256_packs_epi32(lo[2], hi[2])));
    }
    rgb_to_ycbcr_body(rgb + 3 * i, width - i, y + i, cb + i, cr + i);
}

// 16-bit lanes, exact. R and B have one product each: (k·v + 2^15) >> 16 is the high half of
// the product plus the top bit of its low half, _mm256_mulhi_epi16 + (_mm256_mullo_epi16 >> 15),
// with each 17-bit constant split into a multiple of 2^16 (added as a whole multiple of the input,
// which commutes with the >> 16) and a 16-bit rest. G has two products, summed by
// _mm256_madd_epi16 together with the rounding term:
//   R − Y = (91881·v + 2^15) >> 16  = v  + ((26345·v + 2^15) >> 16)
//   G − Y = (−22554·u − 46802·v + 2^15) >> 16 = −v + ((−22554·u + 18734·v + 2^15) >> 16)
//   B − Y = (116130·u + 2^15) >> 16 = 2u + ((−14942·u + 2^15) >> 16)
// (91881 = 2^16 + 26345, −46802 = −2^16 + 18734, 116130 = 2·2^16 − 14942), then saturating packs
// clamp to 0..255 and byte shuffles interleave R, G, B.
IMGTOOL_AVX2_INLINE __m256i avx2_round_mulhi(__m256i a, __m256i k) {
    return _mm256_add_epi16(_mm256_mulhi_epi16(a, k), _mm256_srli_epi16(_mm256_mullo_epi16(a, k), 15));
}

// R, G, B of 16 pixels in 16-bit lanes (unclamped).
IMGTOOL_AVX2_INLINE void ycc_to_rgb16(const std::uint8_t* y, const std::uint8_t* cb, const std::uint8_t* cr,
                                      __m256i& r, __m256i& g, __m256i& b) {
    const __m256i c128 = _mm256_set1_epi16(128);
    const __m256i kr = _mm256_set1_epi16(26345), kb = _mm256_set1_epi16(-14942);
    const __m256i kg = _mm256_set1_epi32(int(std::uint32_t(18734) << 16 | std::uint16_t(-22554)));
    const __m256i half = _mm256_set1_epi32(1 << 15);
    const __m256i l = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(y)));
    const __m256i u = _mm256_sub_epi16(
        _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(cb))), c128);
    const __m256i v = _mm256_sub_epi16(
        _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(cr))), c128);
    r = _mm256_add_epi16(_mm256_add_epi16(l, v), avx2_round_mulhi(v, kr));
    g = _mm256_add_epi16(_mm256_sub_epi16(l, v), avx2_madd16(u, v, kg, half));
    b = _mm256_add_epi16(_mm256_add_epi16(l, _mm256_add_epi16(u, u)), avx2_round_mulhi(u, kb));
}

// pshufb masks: output byte j of the 48 takes channel j % 3 of pixel j / 3 (the same in both lanes).
alignas(32) const std::int8_t kRgbInterleave[9][32] = {
    {0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1, -1, 5, 0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1, -1, 5},
    {-1, 0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1, -1, -1, 0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1, -1},
    {-1, -1, 0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1, -1, -1, 0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1},
    {-1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1, 10, -1, -1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1, 10, -1},
    {5, -1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1, 10, 5, -1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1, 10},
    {-1, 5, -1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1, -1, 5, -1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1},
    {-1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15, -1, -1, -1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15, -1, -1},
    {-1, -1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15, -1, -1, -1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15, -1},
    {10, -1, -1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15, 10, -1, -1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15},
};

// Bytes 16·(m/3) .. 16·(m/3) + 15 of the interleaved 48 of each lane's 16 pixels.
IMGTOOL_AVX2_INLINE __m256i rgb_interleave(__m256i r8, __m256i g8, __m256i b8, int m) {
    const auto* mask = reinterpret_cast<const __m256i*>(kRgbInterleave[m]);
    return _mm256_or_si256(_mm256_or_si256(_mm256_shuffle_epi8(r8, _mm256_load_si256(mask)),
                                           _mm256_shuffle_epi8(g8, _mm256_load_si256(mask + 1))),
                           _mm256_shuffle_epi8(b8, _mm256_load_si256(mask + 2)));
}

__attribute__((target("avx2"))) void ycbcr_to_rgb_avx2(const std::uint8_t* y, const std::uint8_t* cb,
                                                       const std::uint8_t* cr, int width,
                                                       std::uint8_t* rgb) {
    int i = 0;
    // 32 pixels: two halves of 16 converted, packed to bytes (packus interleaves the halves by
    // 8-byte groups; vpermq 0xD8 puts pixels 0..15 in the low lane, 16..31 in the high lane), each
    // lane interleaved into 48 bytes, and the six 16-byte pieces stored in order as three 32-byte
    // stores.
    for (; i + 32 <= width; i += 32) {
        __m256i r0, g0, b0, r1, g1, b1;
        ycc_to_rgb16(y + i, cb + i, cr + i, r0, g0, b0);
        ycc_to_rgb16(y + i + 16, cb + i + 16, cr + i + 16, r1, g1, b1);
        const __m256i r8 = _mm256_permute4x64_epi64(_mm256_packus_epi16(r0, r1), 0xD8);
        const __m256i g8 = _mm256_permute4x64_epi64(_mm256_packus_epi16(g0, g1), 0xD8);
        const __m256i b8 = _mm256_permute4x64_epi64(_mm256_packus_epi16(b0, b1), 0xD8);
        const __m256i o0 = rgb_interleave(r8, g8, b8, 0);  // bytes 0..15 | 48..63
        const __m256i o1 = rgb_interleave(r8, g8, b8, 3);  // bytes 16..31 | 64..79
        const __m256i o2 = rgb_interleave(r8, g8, b8, 6);  // bytes 32..47 | 80..95
        auto* out = reinterpret_cast<__m256i*>(rgb + 3 * i);
        _mm256_storeu_si256(out, _mm256_permute2x128_si256(o0, o1, 0x20));
        _mm256_storeu_si256(out + 1, _mm256_permute2x128_si256(o2, o0, 0x30));
        _mm256_storeu_si256(out + 2, _mm256_permute2x128_si256(o1, o2, 0x31));
    }
    for (; i + 16 <= width; i += 16) {
        __m256i r, g, b;
        ycc_to_rgb16(y + i, cb + i, cr + i, r, g, b);
        const __m256i r8 = _mm256_broadcastsi128_si256(avx2_to_u8(r));
        const __m256i g8 = _mm256_broadcastsi128_si256(avx2_to_u8(g));
        const __m256i b8 = _mm256_broadcastsi128_si256(avx2_to_u8(b));
        auto* out = reinterpret_cast<__m128i*>(rgb + 3 * i);
        _mm_storeu_si128(out, _mm256_castsi256_si128(rgb_interleave(r8, g8, b8, 0)));
        _mm_storeu_si128(out + 1, _mm256_castsi256_si128(rgb_interleave(r8, g8, b8, 3)));
        _mm_storeu_si128(out + 2, _mm256_castsi256_si128(rgb_interleave(r8, g8, b8, 6)));
    }
    ycbcr_to_rgb_body(y + i, cb + i, cr + i, width - i, rgb + 3 * i);
}

bool has_avx2() {
    static const bool avx2 = __builtin_cpu_supports("avx2");
    return avx2;
}

}  // namespace

void rgb_to_ycbcr_row(const std::uint8_t* rgb, int width, std::uint8_t* y, std::uint8_t* cb,
                      std::uint8_t* cr) {
    if (has_avx2()) {
        rgb_to_ycbcr_avx2(rgb, width, y, cb, cr);
    } else {
        rgb_to_ycbcr_body(rgb, width, y, cb, cr);
    }
}

void ycbcr_to_rgb_row(const std::uint8_t* y, const std::uint8_t* cb, const std::uint8_t* cr,
                      int width, std::uint8_t* rgb) {
    if (has_avx2()) {
        ycbcr_to_rgb_avx2(y, cb, cr, width, rgb);
    } else {
        ycbcr_to_rgb_body(y, cb, cr, width, rgb);
    }
}

void ycbcr_to_rgb_row_scalar(const std::uint8_t* y, const std::uint8_t* cb, const std::uint8_t* cr,
                             int width, std::uint8_t* rgb) {
    for (int i = 0; i < width; ++i) {
        const std::int32_t l = y[i];
        rgb[3 * i] = clamp255(l + kDecode.cr_r[cr[i]]);
        rgb[3 * i + 1] = clamp255(l + ((kDecode.cb_g[cb[i]] + kDecode.cr_g[cr[i]]) >> kScaleBits));
        rgb[3 * i + 2] = clamp255(l + kDecode.cb_b[cb[i]]);
    }
}

void rgb_to_ycbcr_row_scalar(const std::uint8_t* rgb, int width, std::uint8_t* y, std::uint8_t* cb,
                             std::uint8_t* cr) {
    rgb_to_ycbcr_body(rgb, width, y, cb, cr);
}

namespace {

// 16 outputs at a time: the byte pairs summed into 16-bit lanes by _mm256_maddubs_epi16 (with
// factors 1), the rows added, libjpeg's alternating bias, the shift, packed back.
template <bool TwoRows>
__attribute__((target("avx2"))) int downsample_avx2(const std::uint8_t* in0, const std::uint8_t* in1,
                                                    int out_width, std::uint8_t* out) {
    const __m256i ones = _mm256_set1_epi8(1);
    const __m256i bias = TwoRows ? _mm256_set1_epi32(0x00020001) : _mm256_set1_epi32(0x00010000);
    int i = 0;
    for (; i + 16 <= out_width; i += 16) {
        __m256i sum = _mm256_maddubs_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(in0 + 2 * i)), ones);
        if constexpr (TwoRows) {
            sum = _mm256_add_epi16(sum, _mm256_maddubs_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(in1 + 2 * i)), ones));
        }
        const __m256i v = _mm256_srli_epi16(_mm256_add_epi16(sum, bias), TwoRows ? 2 : 1);
        const __m256i p = _mm256_permute4x64_epi64(_mm256_packus_epi16(v, v), 0x08);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), _mm256_castsi256_si128(p));
    }
    return i;
}

}  // namespace

void downsample_h2v1(const std::uint8_t* in, int out_width, std::uint8_t* out) {
    int i = has_avx2() ? downsample_avx2<false>(in, nullptr, out_width, out) : 0;
    for (; i < out_width; ++i) {
        out[i] = static_cast<std::uint8_t>((in[2 * i] + in[2 * i + 1] + (i & 1)) >> 1);
    }
}

void downsample_h2v2(const std::uint8_t* in0, const std::uint8_t* in1, int out_width,
                     std::uint8_t* out) {
    int i = has_avx2() ? downsample_avx2<true>(in0, in1, out_width, out) : 0;
    for (; i < out_width; ++i) {
        out[i] = static_cast<std::uint8_t>(
            (in0[2 * i] + in0[2 * i + 1] + in1[2 * i] + in1[2 * i + 1] + 1 + (i & 1)) >> 2);
    }
}

namespace {

// Interior inputs [1, width − 1) of the h2v1 triangle filter, 16 at a time: in 16-bit lanes
// (3·x + left + 1) >> 2 and (3·x + right + 2) >> 2, packed back and interleaved.
__attribute__((target("avx2"))) int h2v1_interior_avx2(const std::uint8_t* in, int width, std::uint8_t* out) {
    const __m256i one = _mm256_set1_epi16(1), two = _mm256_set1_epi16(2);
    int i = 1;
    for (; i + 16 <= width - 1; i += 16) {
        const __m256i c = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i)));
        const __m256i l = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i - 1)));
        const __m256i r = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i + 1)));
        const __m256i c3 = _mm256_add_epi16(_mm256_add_epi16(c, c), c);
        const __m256i even = _mm256_srli_epi16(_mm256_add_epi16(_mm256_add_epi16(c3, l), one), 2);
        const __m256i odd = _mm256_srli_epi16(_mm256_add_epi16(_mm256_add_epi16(c3, r), two), 2);
        // Bytes of even and odd, interleaved: e0 o0 e1 o1 ...
        const __m256i inter = _mm256_or_si256(even, _mm256_slli_epi16(odd, 8));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + 2 * i), inter);
    }
    return i;
}

}  // namespace

void upsample_h2v1_fancy(const std::uint8_t* in, int width, std::uint8_t* out) {
    // First column: the left output has no left neighbour and copies the input.
    out[0] = in[0];
    out[1] = static_cast<std::uint8_t>((in[0] * 3 + in[1] + 2) >> 2);
    int i = has_avx2() && width > 17 ? h2v1_interior_avx2(in, width, out) : 1;
    for (; i < width - 1; ++i) {
        const int v = in[i] * 3;
        out[2 * i] = static_cast<std::uint8_t>((v + in[i - 1] + 1) >> 2);
        out[2 * i + 1] = static_cast<std::uint8_t>((v + in[i + 1] + 2) >> 2);
    }
    if (width >= 2) {
        const int i = width - 1;
        out[2 * i] = static_cast<std::uint8_t>((in[i] * 3 + in[i - 1] + 1) >> 2);
        out[2 * i + 1] = in[i];
    }
}

namespace {

// Interior columns 1 .. width-2 of the h2v2 triangle filter, written for vectorization: the
// vertical sums first, then the two horizontal taps per input column.
[[gnu::always_inline]] inline void h2v2_interior(const std::uint8_t* near, const std::uint8_t* far,
                                                 int width, std::uint8_t* out) {
    constexpr int kChunk = 1024;
    std::uint16_t sum[kChunk + 2];
    for (int base = 1; base < width - 1; base += kChunk) {
        const int end = std::min(base + kChunk, width - 1);  // columns [base, end)
        const int n = end - base + 2;                       // sums of columns base-1 .. end
        for (int j = 0; j < n; ++j) {
            sum[j] = static_cast<std::uint16_t>(near[base - 1 + j] * 3 + far[base - 1 + j]);
        }
        std::uint8_t* o = out + 2 * base;
        for (int j = 1; j < n - 1; ++j) {
            const int c = sum[j] * 3;
            o[2 * (j - 1)] = static_cast<std::uint8_t>((c + sum[j - 1] + 8) >> 4);
            o[2 * (j - 1) + 1] = static_cast<std::uint8_t>((c + sum[j + 1] + 7) >> 4);
        }
    }
}

// 3·near + far of 16 columns from column i, in 16-bit lanes.
IMGTOOL_AVX2_INLINE __m256i h2v2_colsum(const std::uint8_t* near, const std::uint8_t* far, int i) {
    const __m256i n = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(near + i)));
    const __m256i f = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(far + i)));
    return _mm256_add_epi16(_mm256_add_epi16(n, _mm256_slli_epi16(n, 1)), f);
}

// 16 input columns at a time: the column sums at i − 1, i and i + 1 from three unaligned loads;
// even output (3·s[i] + s[i−1] + 8) >> 4 and odd output (3·s[i] + s[i+1] + 7) >> 4 (at most
// 4080 + 8, 12 bits) combine into one 16-bit lane, even | odd << 8, which is the two output
// bytes in memory order.
__attribute__((target("avx2"))) void h2v2_interior_avx2(const std::uint8_t* near,
                                                        const std::uint8_t* far, int width,
                                                        std::uint8_t* out) {
    const __m256i c8 = _mm256_set1_epi16(8), c7 = _mm256_set1_epi16(7);
    int i = 1;
    for (; i + 16 <= width - 1; i += 16) {
        const __m256i l = h2v2_colsum(near, far, i - 1), c = h2v2_colsum(near, far, i),
                      r = h2v2_colsum(near, far, i + 1);
        const __m256i c3 = _mm256_add_epi16(c, _mm256_slli_epi16(c, 1));
        const __m256i even = _mm256_srli_epi16(_mm256_add_epi16(_mm256_add_epi16(c3, l), c8), 4);
        const __m256i odd = _mm256_srli_epi16(_mm256_add_epi16(_mm256_add_epi16(c3, r), c7), 4);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + 2 * i), _mm256_or_si256(even, _mm256_slli_epi16(odd, 8)));
    }
    for (; i < width - 1; ++i) {
        const int l = near[i - 1] * 3 + far[i - 1], c = near[i] * 3 + far[i], r = near[i + 1] * 3 + far[i + 1];
        out[2 * i] = static_cast<std::uint8_t>((c * 3 + l + 8) >> 4);
        out[2 * i + 1] = static_cast<std::uint8_t>((c * 3 + r + 7) >> 4);
    }
}

}  // namespace

void upsample_h2v2_fancy(const std::uint8_t* near, const std::uint8_t* far, int width,
                         std::uint8_t* out) {
    auto colsum = [&](int i) { return near[i] * 3 + far[i]; };
    // First column (no left neighbour); when width == 1, column 1 is read as libjpeg does.
    const int c0 = colsum(0), c1 = colsum(1);
    out[0] = static_cast<std::uint8_t>((c0 * 4 + 8) >> 4);
    out[1] = static_cast<std::uint8_t>((c0 * 3 + c1 + 7) >> 4);
    if (width < 2) return;
    if (has_avx2()) {
        h2v2_interior_avx2(near, far, width, out);
    } else {
        h2v2_interior(near, far, width, out);
    }
    const int i = width - 1;
    const int last = colsum(i - 1), cur = colsum(i);
    out[2 * i] = static_cast<std::uint8_t>((cur * 3 + last + 8) >> 4);
    out[2 * i + 1] = static_cast<std::uint8_t>((cur * 4 + 7) >> 4);
}

void upsample_v2_fancy(const std::uint8_t* near, const std::uint8_t* far, int width, bool lower,
                       std::uint8_t* out) {
    const int bias = lower ? 2 : 1;
    for (int i = 0; i < width; ++i) {
        out[i] = static_cast<std::uint8_t>((near[i] * 3 + far[i] + bias) >> 2);
    }
}

void upsample_box_row(const std::uint8_t* in, int width, int factor, std::uint8_t* out) {
    for (int i = 0; i < width; ++i) {
        for (int k = 0; k < factor; ++k) out[i * factor + k] = in[i];
    }
}

}  // namespace imgtool::codec::jpeg
