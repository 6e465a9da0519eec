// 8×8 DCT implementations; see dct.hpp for the definitions and conventions.
#include "codec/jpeg/detail/dct_impl.hpp"

#include <algorithm>
#include <cstring>

#include <emmintrin.h>
#include <array>
#include <climits>
#include <cmath>
#include <numbers>

namespace imgtool::codec::jpeg {

namespace {

// c[u][x] = C(u)/2 · cos((2x+1)uπ/16): one 1-D orthonormal DCT-II row per u.
template <class T>
std::array<T, 64> cosine_matrix() {
    std::array<T, 64> c{};
    for (int u = 0; u < 8; ++u) {
        const double cu = u == 0 ? std::numbers::sqrt2 / 2 : 1.0;
        for (int x = 0; x < 8; ++x) {
            c[u * 8 + x] = static_cast<T>(cu / 2 * std::cos((2 * x + 1) * u * std::numbers::pi / 16));
        }
    }
    return c;
}

const std::array<double, 64> kCosD = cosine_matrix<double>();
const std::array<float, 64> kCosF = cosine_matrix<float>();

}  // namespace

void fdct_reference(const double in[64], double out[64]) {
    for (int v = 0; v < 8; ++v) {
        for (int u = 0; u < 8; ++u) {
            double s = 0;
            for (int y = 0; y < 8; ++y) {
                for (int x = 0; x < 8; ++x) s += in[y * 8 + x] * kCosD[v * 8 + y] * kCosD[u * 8 + x];
            }
            out[v * 8 + u] = s;
        }
    }
}

void idct_reference(const double in[64], double out[64]) {
    for (int y = 0; y < 8; ++y) {
        for (int x = 0; x < 8; ++x) {
            double s = 0;
            for (int v = 0; v < 8; ++v) {
                for (int u = 0; u < 8; ++u) s += in[v * 8 + u] * kCosD[v * 8 + y] * kCosD[u * 8 + x];
            }
            out[y * 8 + x] = s;
        }
    }
}

// Separable: tmp = rows transformed, then columns. Forward uses c, inverse its transpose.
void fdct_float(const float in[64], float out[64]) {
    float tmp[64];
    for (int y = 0; y < 8; ++y) {
        for (int u = 0; u < 8; ++u) {
            float s = 0;
            for (int x = 0; x < 8; ++x) s += in[y * 8 + x] * kCosF[u * 8 + x];
            tmp[y * 8 + u] = s;
        }
    }
    for (int u = 0; u < 8; ++u) {
        for (int v = 0; v < 8; ++v) {
            float s = 0;
            for (int y = 0; y < 8; ++y) s += tmp[y * 8 + u] * kCosF[v * 8 + y];
            out[v * 8 + u] = s;
        }
    }
}

void idct_float(const float in[64], float out[64]) {
    float tmp[64];
    for (int v = 0; v < 8; ++v) {
        for (int x = 0; x < 8; ++x) {
            float s = 0;
            for (int u = 0; u < 8; ++u) s += in[v * 8 + u] * kCosF[u * 8 + x];
            tmp[v * 8 + x] = s;
        }
    }
    for (int x = 0; x < 8; ++x) {
        for (int y = 0; y < 8; ++y) {
            float s = 0;
            for (int v = 0; v < 8; ++v) s += tmp[v * 8 + x] * kCosF[v * 8 + y];
            out[y * 8 + x] = s;
        }
    }
}

// ---- Loeffler–Ligtenberg–Moschytz in fixed point --------------------------------------------
// Constants are round(c · 2^13) for the rotation factors c of the LLM flow graph.
namespace {

constexpr int kConstBits = 13;
constexpr int kPass1Bits = 2;
constexpr std::int32_t F0_298631336 = 2446, F0_390180644 = 3196, F0_541196100 = 4433,
                       F0_765366865 = 6270, F0_899976223 = 7373, F1_175875602 = 9633,
                       F1_501321110 = 12299, F1_847759065 = 15137, F1_961570560 = 16069,
                       F2_053119869 = 16819, F2_562915447 = 20995, F3_072711026 = 25172;

// The inverse uses 64-bit arithmetic (libjpeg's JLONG): a hostile block of large coefficients
// cannot overflow.
using Wide = std::int64_t;

constexpr std::int32_t descale(std::int32_t x, int n) { return (x + (1 << (n - 1))) >> n; }
constexpr Wide descale64(Wide x, int n) { return (x + (Wide{1} << (n - 1))) >> n; }

// One forward 1-D pass over 8 values at p[0], p[s], ..., p[7s]; `final` selects the descaling
// of the second (column) pass.
template <bool Final>
inline void fdct_pass(std::int32_t* p, int s) {
    const std::int32_t tmp0 = p[0] + p[7 * s], tmp7 = p[0] - p[7 * s];
    const std::int32_t tmp1 = p[s] + p[6 * s], tmp6 = p[s] - p[6 * s];
    const std::int32_t tmp2 = p[2 * s] + p[5 * s], tmp5 = p[2 * s] - p[5 * s];
    const std::int32_t tmp3 = p[3 * s] + p[4 * s], tmp4 = p[3 * s] - p[4 * s];
    const std::int32_t tmp10 = tmp0 + tmp3, tmp13 = tmp0 - tmp3;
    const std::int32_t tmp11 = tmp1 + tmp2, tmp12 = tmp1 - tmp2;
    constexpr int kOdd = Final ? kConstBits + kPass1Bits : kConstBits - kPass1Bits;
    if constexpr (Final) {
        p[0] = descale(tmp10 + tmp11, kPass1Bits);
        p[4 * s] = descale(tmp10 - tmp11, kPass1Bits);
    } else {
        p[0] = (tmp10 + tmp11) * (1 << kPass1Bits);
        p[4 * s] = (tmp10 - tmp11) * (1 << kPass1Bits);
    }
    const std::int32_t z1 = (tmp12 + tmp13) * F0_541196100;
    p[2 * s] = descale(z1 + tmp13 * F0_765366865, kOdd);
    p[6 * s] = descale(z1 - tmp12 * F1_847759065, kOdd);
    // Odd part (Figure 1 of the LLM paper).
    std::int32_t z3 = tmp4 + tmp6, z4 = tmp5 + tmp7;
    const std::int32_t z5 = (z3 + z4) * F1_175875602;
    const std::int32_t z1o = -(tmp4 + tmp7) * F0_899976223;
    const std::int32_t z2o = -(tmp5 + tmp6) * F2_562915447;
    z3 = -z3 * F1_961570560 + z5;
    z4 = -z4 * F0_390180644 + z5;
    p[7 * s] = descale(tmp4 * F0_298631336 + z1o + z3, kOdd);
    p[5 * s] = descale(tmp5 * F2_053119869 + z2o + z4, kOdd);
    p[3 * s] = descale(tmp6 * F3_072711026 + z2o + z3, kOdd);
    p[s] = descale(tmp7 * F1_501321110 + z1o + z4, kOdd);
}

// Forward descaling above; one inverse 1-D pass: in[0], in[s], ... -> out0..out7 before descaling (scaled by 2^13).
struct Idct8 {
    Wide o[8];
};

inline Idct8 idct_pass(Wide i0, Wide i1, Wide i2, Wide i3, Wide i4, Wide i5, Wide i6, Wide i7) {
    // Even part.
    const Wide z1 = (i2 + i6) * F0_541196100;
    const Wide tmp2 = z1 - i6 * F1_847759065;
    const Wide tmp3 = z1 + i2 * F0_765366865;
    const Wide tmp0 = (i0 + i4) * (1 << kConstBits);
    const Wide tmp1 = (i0 - i4) * (1 << kConstBits);
    const Wide tmp10 = tmp0 + tmp3, tmp13 = tmp0 - tmp3;
    const Wide tmp11 = tmp1 + tmp2, tmp12 = tmp1 - tmp2;
    // Odd part.
    Wide z3 = i7 + i3, z4 = i5 + i1;
    const Wide z5 = (z3 + z4) * F1_175875602;
    const Wide zo1 = -(i7 + i1) * F0_899976223;
    const Wide zo2 = -(i5 + i3) * F2_562915447;
    z3 = -z3 * F1_961570560 + z5;
    z4 = -z4 * F0_390180644 + z5;
    const Wide t0 = i7 * F0_298631336 + zo1 + z3;
    const Wide t1 = i5 * F2_053119869 + zo2 + z4;
    const Wide t2 = i3 * F3_072711026 + zo2 + z3;
    const Wide t3 = i1 * F1_501321110 + zo1 + z4;
    return {{tmp10 + t3, tmp11 + t2, tmp12 + t1, tmp13 + t0, tmp13 - t0, tmp12 - t1, tmp11 - t2,
             tmp10 - t3}};
}

// Both inverse passes; store(r, c, v) receives the final value (descaled, not level shifted).
// Column/row shortcut: when all AC inputs of a 1-D transform are zero its output is constant.
template <class Store>
inline void idct_islow_impl(const std::int16_t* coef, const std::uint16_t* quant, Store store) {
    Wide ws[64];
    for (int c = 0; c < 8; ++c) {
        const std::int16_t* in = coef + c;
        const std::uint16_t* q = quant + c;
        if ((in[8] | in[16] | in[24] | in[32] | in[40] | in[48] | in[56]) == 0) {
            // Column with only a DC term: the 1-D transform is constant.
            const Wide dc = Wide{in[0]} * q[0] * (1 << kPass1Bits);
            for (int r = 0; r < 8; ++r) ws[r * 8 + c] = dc;
            continue;
        }
        const Idct8 t = idct_pass(Wide{in[0]} * q[0], Wide{in[8]} * q[8], Wide{in[16]} * q[16],
                                  Wide{in[24]} * q[24], Wide{in[32]} * q[32], Wide{in[40]} * q[40],
                                  Wide{in[48]} * q[48], Wide{in[56]} * q[56]);
        for (int r = 0; r < 8; ++r) ws[r * 8 + c] = descale64(t.o[r], kConstBits - kPass1Bits);
    }
    constexpr int kFinal = kConstBits + kPass1Bits + 3;
    for (int r = 0; r < 8; ++r) {
        const Wide* w = ws + r * 8;
        if ((w[1] | w[2] | w[3] | w[4] | w[5] | w[6] | w[7]) == 0) {
            const Wide v = descale64(w[0], kPass1Bits + 3);
            for (int c = 0; c < 8; ++c) store(r, c, v);
            continue;
        }
        const Idct8 t = idct_pass(w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7]);
        for (int c = 0; c < 8; ++c) store(r, c, descale64(t.o[c], kFinal));
    }
}

}  // namespace

namespace detail {
void idct_islow_u8_avx2(const std::int16_t* coef, const std::uint16_t* quant, std::uint8_t* out,
                        std::ptrdiff_t stride);
void fdct_islow_avx2(std::int32_t* data);
}  // namespace detail

bool dct_has_avx2() {
    static const bool avx2 = __builtin_cpu_supports("avx2");
    return avx2;
}

void fdct_islow_scalar(std::int32_t data[64]) {
    for (int r = 0; r < 8; ++r) fdct_pass<false>(data + r * 8, 1);
    for (int c = 0; c < 8; ++c) fdct_pass<true>(data + c, 8);
}

QuantDivisors::QuantDivisors(const std::uint16_t quant[64]) {
    for (int i = 0; i < 64; ++i) {
        const std::uint32_t d = std::uint32_t(quant[i]) * 8;
        half[i] = d / 2;
        recip[i] = static_cast<std::uint32_t>(((std::uint64_t{1} << 32) + d - 1) / d);
        if (d > 16384) {
            fits16 = false;
            continue;
        }
        int l = 0;
        while ((std::uint32_t{1} << l) < d) ++l;  // ceil(log2 d), 3..14
        half16[i] = static_cast<std::uint16_t>(d / 2);
        recip16[i] = static_cast<std::uint16_t>((std::uint64_t{1} << (15 + l)) / d + 1);
        scale16[i] = static_cast<std::uint16_t>(1u << (17 - l));
    }
}

namespace detail {
void fdct_quantize_avx2(const std::uint8_t* src, std::ptrdiff_t stride, const QuantDivisors& q,
                        std::int16_t* out);
void fdct_quantize_pair_avx2(const std::uint8_t* src, std::ptrdiff_t stride, const QuantDivisors& q,
                             std::int16_t* out0, std::int16_t* out1);
}  // namespace detail

namespace detail {
bool idct_islow_u8_pair_avx2(const std::int16_t* c0, const std::int16_t* c1, const std::uint16_t* quant,
                             std::uint8_t* out, std::ptrdiff_t stride);
}  // namespace detail



void fdct_quantize_row(const std::uint8_t* src, std::ptrdiff_t stride, int blocks,
                       const QuantDivisors& q, std::int16_t* out) {
    int b = 0;
    if (dct_has_avx2() && q.fits16) {
        for (; b + 2 <= blocks; b += 2) {
            detail::fdct_quantize_pair_avx2(src + 8 * b, stride, q, out + 64 * b, out + 64 * (b + 1));
        }
    }
    for (; b < blocks; ++b) fdct_quantize(src + 8 * b, stride, q, out + 64 * b);
}

void fdct_quantize_scalar(const std::uint8_t* src, std::ptrdiff_t stride, const QuantDivisors& q,
                          std::int16_t out[64]) {
    std::int32_t data[64];
    for (int y = 0; y < 8; ++y) {
        for (int x = 0; x < 8; ++x) data[y * 8 + x] = src[y * stride + x] - 128;
    }
    fdct_islow_scalar(data);
    for (int i = 0; i < 64; ++i) {
        const std::int32_t v = data[i];
        const std::uint32_t a = static_cast<std::uint32_t>(v < 0 ? -v : v) + q.half[i];
        const auto r = static_cast<std::int32_t>((std::uint64_t{a} * q.recip[i]) >> 32);
        out[i] = static_cast<std::int16_t>(v < 0 ? -r : r);
    }
}

void fdct_quantize(const std::uint8_t* src, std::ptrdiff_t stride, const QuantDivisors& q,
                   std::int16_t out[64]) {
    if (dct_has_avx2()) {
        detail::fdct_quantize_avx2(src, stride, q, out);
    } else {
        fdct_quantize_scalar(src, stride, q, out);
    }
}

void fdct_islow(std::int32_t data[64]) {
    if (dct_has_avx2()) {
        detail::fdct_islow_avx2(data);
    } else {
        fdct_islow_scalar(data);
    }
}

void idct_islow(const std::int16_t coef[64], const std::uint16_t quant[64], std::int32_t out[64]) {
    idct_islow_impl(coef, quant, [out](int r, int c, Wide v) {
        out[r * 8 + c] = static_cast<std::int32_t>(std::clamp<Wide>(v, INT32_MIN, INT32_MAX));
    });
}

namespace {

// True when every AC coefficient of the block is 0 (SSE2: eight 16-byte compares).
bool dc_only(const std::int16_t* coef) {
    const auto* p = reinterpret_cast<const __m128i*>(coef);
    __m128i any = _mm_and_si128(_mm_loadu_si128(p), _mm_set_epi16(-1, -1, -1, -1, -1, -1, -1, 0));
    for (int i = 1; i < 8; ++i) any = _mm_or_si128(any, _mm_loadu_si128(p + i));
    return _mm_movemask_epi8(_mm_cmpeq_epi8(any, _mm_setzero_si128())) == 0xFFFF;
}

// A block with only its DC coefficient (most chroma blocks, many luma blocks at moderate
// quality): both passes reduce to one value. Pass 1 gives 4·c·q in column 0 (the DC term scaled
// by 2^CONST_BITS and descaled by CONST_BITS − PASS1_BITS), pass 2 gives
// descale(4·c·q · 2^CONST_BITS, CONST_BITS + PASS1_BITS + 3) = (c·q + 4) >> 3 everywhere — the
// value the full computation gives, exactly (DctTest.DcOnlyBlocksEqualTheFullTransform).
void idct_dc_only(const std::int16_t* coef, const std::uint16_t* quant, std::uint8_t* out,
                  std::ptrdiff_t stride) {
    const Wide dc = Wide{coef[0]} * quant[0];
    const auto v = static_cast<std::uint8_t>(std::clamp<Wide>(((dc + 4) >> 3) + 128, 0, 255));
    for (int r = 0; r < 8; ++r) std::memset(out + r * stride, v, 8);
}

void idct_full(const std::int16_t* coef, const std::uint16_t* quant, std::uint8_t* out,
               std::ptrdiff_t stride) {
    if (dct_has_avx2()) {
        detail::idct_islow_u8_avx2(coef, quant, out, stride);
    } else {
        idct_islow_u8_scalar(coef, quant, out, stride);
    }
}

}  // namespace

void idct_islow_u8(const std::int16_t coef[64], const std::uint16_t quant[64], std::uint8_t* out,
                   std::ptrdiff_t stride) {
    if (dc_only(coef)) {
        idct_dc_only(coef, quant, out, stride);
    } else {
        idct_full(coef, quant, out, stride);
    }
}

namespace {

// The row loop of idct_islow_u8_row; with Clear, each block is left all zero after its transform
// (a DC-only block needs only its first coefficient cleared), while it is still in L1.
template <bool Clear>
void idct_row_impl(std::int16_t* coef, const std::uint16_t quant[64], std::uint8_t* out,
                   std::ptrdiff_t stride, int blocks) {
    const bool avx2 = dct_has_avx2();
    // Sixteen 16-byte stores per block, inline (a memset call per block costs more).
    auto clear = [](std::int16_t* c, int n) {
        if constexpr (Clear) {
            auto* p = reinterpret_cast<__m128i*>(c);
            for (int i = 0; i < 8 * n; ++i) _mm_storeu_si128(p + i, _mm_setzero_si128());
        }
    };
    for (int b = 0; b < blocks;) {
        std::int16_t* c = coef + 64 * std::size_t(b);
        if (dc_only(c)) {
            idct_dc_only(c, quant, out + 8 * b, stride);
            if constexpr (Clear) c[0] = 0;
            ++b;
            continue;
        }
        if (avx2 && b + 1 < blocks && !dc_only(c + 64) &&
            detail::idct_islow_u8_pair_avx2(c, c + 64, quant, out + 8 * b, stride)) {
            clear(c, 2);
            b += 2;
            continue;
        }
        idct_full(c, quant, out + 8 * b, stride);
        clear(c, 1);
        ++b;
    }
}

}  // namespace

void idct_islow_u8_row(const std::int16_t* coef, const std::uint16_t quant[64], std::uint8_t* out,
                       std::ptrdiff_t stride, int blocks) {
    idct_row_impl<false>(const_cast<std::int16_t*>(coef), quant, out, stride, blocks);
}

void idct_islow_u8_row_clear(std::int16_t* coef, const std::uint16_t quant[64], std::uint8_t* out,
                             std::ptrdiff_t stride, int blocks) {
    idct_row_impl<true>(coef, quant, out, stride, blocks);
}

void idct_islow_u8_scalar(const std::int16_t coef[64], const std::uint16_t quant[64],
                          std::uint8_t* out, std::ptrdiff_t stride) {
    idct_islow_impl(coef, quant, [out, stride](int r, int c, Wide v) {
        out[r * stride + c] = static_cast<std::uint8_t>(std::clamp<Wide>(v + 128, 0, 255));
    });
}

}  // namespace imgtool::codec::jpeg
