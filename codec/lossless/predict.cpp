// Difference coding: PNG's filters (PNG spec 2nd ed., section 9) including Paeth, the MED
// predictor of LOCO-I / JPEG-LS (Weinberger, Seroussi, Sapiro, IEEE TIP 2000), the HP1
// reversible colour transform of JPEG-LS part 2 (R−G, G, B−G modulo 2^bits, centred), per-row
// predictor choice and modular zigzag residuals in planes. Layout and conventions:
// codec/lossless/predict.hpp.
//
// Work is done a row at a time on planar copies of the current and the previous row (after the
// RCT), so every inner loop is a plain loop over x with the predictor a template parameter.
#include "codec/lossless/predict.hpp"
#include "codec/lossless/detail/predict_kernels.hpp"

#include <algorithm>
#include <cstring>
#include <type_traits>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "color/core/checked_math.hpp"

namespace imgtool::codec {

namespace {

template <class T>
constexpr int kBits = int(sizeof(T)) * 8;

// DiffOptions::sampled_choice: rows wider than kSampleMinWidth choose their predictor from runs
// of kSampleRun columns every kSampleStride columns (a quarter of the row).
constexpr int kSampleMinWidth = 64;
constexpr int kSampleRun = 32;
constexpr int kSampleStride = 128;

// Residuals of row `cur` under predictor P (zigzagged) into out; returns their sum. The sum is
// kept in 32 bits over blocks of 2^15 samples (at most 2^15 · 65535 < 2^31), so the loop
// vectorizes with 32-bit lanes.
template <class T, Predictor P>
std::uint64_t residual_row(const T* __restrict cur, const T* __restrict prev, T* __restrict out,
                           int w) {
    constexpr int bits = kBits<T>;
    if (w <= 0) return 0;
    const int pred0 = predictor_value(P, 0, prev[0], 0);
    out[0] = T(zigzag(std::uint32_t(T(cur[0] - pred0)), bits));
    std::uint64_t cost = out[0];
    for (int x0 = 1, x1; x0 < w; x0 = x1) {
        x1 = x0 + std::min(w - x0, 1 << 15);
        std::uint32_t block = 0;
        for (int x = x0; x < x1; ++x) {
            const int pred = predictor_value(P, cur[x - 1], prev[x], prev[x - 1]);
            const T z = T(zigzag(std::uint32_t(T(cur[x] - pred)), bits));
            out[x] = z;
            block += z;
        }
        cost += block;
    }
    return cost;
}

// Sum of the zigzag residuals of cur[x0, x1) under predictor P (1 <= x0 <= x1, x1 - x0 <= 2^15:
// the 32-bit sum cannot overflow), without storing them.
template <class T, Predictor P>
std::uint32_t residual_cost(const T* __restrict cur, const T* __restrict prev, int x0, int x1) {
    constexpr int bits = kBits<T>;
    std::uint32_t sum = 0;
    for (int x = x0; x < x1; ++x) {
        const int pred = predictor_value(P, cur[x - 1], prev[x], prev[x - 1]);
        sum += zigzag(std::uint32_t(T(cur[x] - pred)), bits);
    }
    return sum;
}

// A row of 16-bit residuals into its high-byte plane row `hi` and the low-byte plane row a
// plane further on.
template <class T>
void split_planes(const T* r, std::size_t n, std::uint8_t* hi, std::size_t plane) {
    std::uint8_t* lo = hi + plane;
    for (std::size_t x = 0; x < n; ++x) {
        hi[x] = std::uint8_t(r[x] >> 8);
        lo[x] = std::uint8_t(r[x]);
    }
}

// Calls f(std::integral_constant<Predictor, P>{}) for the runtime predictor p: the per-row loops
// are instantiated per predictor, and this is their one dispatch.
template <class F>
decltype(auto) with_predictor(Predictor p, F&& f) {
    using P = Predictor;
    switch (p) {
        case P::none: return f(std::integral_constant<P, P::none>{});
        case P::left: return f(std::integral_constant<P, P::left>{});
        case P::up: return f(std::integral_constant<P, P::up>{});
        case P::average: return f(std::integral_constant<P, P::average>{});
        case P::paeth: return f(std::integral_constant<P, P::paeth>{});
        case P::med: break;
    }
    return f(std::integral_constant<P, P::med>{});
}

template <class T>
std::uint32_t residual_cost(Predictor p, const T* cur, const T* prev, int x0, int x1) {
    return with_predictor(p, [&](auto k) { return residual_cost<T, decltype(k)::value>(cur, prev, x0, x1); });
}

template <class T>
std::uint64_t residual_row(Predictor p, const T* cur, const T* prev, T* out, int w) {
    return with_predictor(p, [&](auto k) { return residual_row<T, decltype(k)::value>(cur, prev, out, w); });
}

// Reconstructs the C planar rows cur[k·n + x] from their residuals under predictor P, given the
// previous rows prev. Residual plane k of the row is lo[k] (uint8), or hi[k] << 8 | lo[k]
// (uint16). With a left neighbour the work is a serial chain per channel, so the channels are
// interleaved in one loop over x (C independent chains), with the left and up-left neighbours
// held in registers rather than stored and reloaded.
template <class T, Predictor P, int C>
void reconstruct_row(const std::uint8_t* const* hi, const std::uint8_t* const* lo,
                     const T* __restrict prev, T* __restrict cur, std::size_t n) {
    constexpr int bits = kBits<T>;
    const std::uint8_t* h[C];
    const std::uint8_t* l[C];
    for (int k = 0; k < C; ++k) {
        h[k] = hi[k];
        l[k] = lo[k];
    }
    auto residual = [&](int k, std::size_t x) -> std::uint32_t {
        if constexpr (sizeof(T) == 1) {
            return unzigzag(l[k][x], bits);
        } else {
            return unzigzag(std::uint32_t(h[k][x]) << 8 | l[k][x], bits);
        }
    };
    if (n == 0) return;
    if constexpr (P == Predictor::none || P == Predictor::up) {
        for (int k = 0; k < C; ++k) {  // no dependence on the left neighbour: vectorizes
            const T* pk = prev + k * n;
            T* ck = cur + k * n;
            for (std::size_t x = 0; x < n; ++x) {
                ck[x] = T(std::uint32_t(predictor_value(P, 0, pk[x], 0)) + residual(k, x));
            }
        }
    } else {
        int a[C], c[C];
        for (int k = 0; k < C; ++k) {
            c[k] = prev[k * n];
            a[k] = T(std::uint32_t(predictor_value(P, 0, c[k], 0)) + residual(k, 0));
            cur[k * n] = T(a[k]);
        }
        for (std::size_t x = 1; x < n; ++x) {
            for (int k = 0; k < C; ++k) {
                const int b = prev[k * n + x];
                a[k] = T(std::uint32_t(predictor_value(P, a[k], b, c[k])) + residual(k, x));
                cur[k * n + x] = T(a[k]);
                c[k] = b;
            }
        }
    }
}

template <class T, int C>
void reconstruct_row(Predictor p, const std::uint8_t* const* hi, const std::uint8_t* const* lo,
                     const T* prev, T* cur, std::size_t n) {
    with_predictor(p, [&](auto k) { reconstruct_row<T, decltype(k)::value, C>(hi, lo, prev, cur, n); });
}

template <class T>
void reconstruct_row(Predictor p, int channels, const std::uint8_t* const* hi,
                     const std::uint8_t* const* lo, const T* prev, T* cur, std::size_t n) {
    switch (channels) {
        case 1: return reconstruct_row<T, 1>(p, hi, lo, prev, cur, n);
        case 2: return reconstruct_row<T, 2>(p, hi, lo, prev, cur, n);
        case 3: return reconstruct_row<T, 3>(p, hi, lo, prev, cur, n);
        default: return reconstruct_row<T, 4>(p, hi, lo, prev, cur, n);
    }
}

// Interleaved row src (C channels) → planes[k·w + x], then the forward RCT.
template <class T, int C>
void load_row(const T* src, int w, bool rct, T* planes) {
    const std::size_t n = std::size_t(w);
    for (std::size_t x = 0; x < n; ++x) {
        for (int k = 0; k < C; ++k) planes[k * n + x] = src[x * C + k];
    }
    if constexpr (C >= 3) {
        if (rct) {
            constexpr std::uint32_t h = std::uint32_t{1} << (kBits<T> - 1);
            T* p0 = planes;
            T* p1 = planes + n;
            T* p2 = planes + 2 * n;
            for (std::size_t x = 0; x < n; ++x) {
                const std::uint32_t r = p0[x], g = p1[x], b = p2[x];
                p0[x] = T(g);
                p1[x] = T(r - g + h);
                p2[x] = T(b - g + h);
            }
        }
    } else {
        (void)rct;
    }
}

// planes → interleaved row dst, undoing the RCT on the way.
template <class T, int C>
void store_row(const T* planes, int w, bool rct, T* dst) {
    const std::size_t n = std::size_t(w);
    if constexpr (C >= 3) {
        if (rct) {
            constexpr std::uint32_t h = std::uint32_t{1} << (kBits<T> - 1);
            const T* p0 = planes;
            const T* p1 = planes + n;
            const T* p2 = planes + 2 * n;
            for (std::size_t x = 0; x < n; ++x) {
                const std::uint32_t g = p0[x];
                dst[x * C + 0] = T(p1[x] + g - h);
                dst[x * C + 1] = T(g);
                dst[x * C + 2] = T(p2[x] + g - h);
                if constexpr (C == 4) dst[x * C + 3] = planes[3 * n + x];
            }
            return;
        }
    } else {
        (void)rct;
    }
    for (std::size_t x = 0; x < n; ++x) {
        for (int k = 0; k < C; ++k) dst[x * C + k] = planes[k * n + x];
    }
}

template <class T>
void load_row(const T* src, int w, int channels, bool rct, T* planes) {
    switch (channels) {
        case 1: return load_row<T, 1>(src, w, rct, planes);
        case 2: return load_row<T, 2>(src, w, rct, planes);
        case 3: return load_row<T, 3>(src, w, rct, planes);
        default: return load_row<T, 4>(src, w, rct, planes);
    }
}

template <class T>
void store_row(const T* planes, int w, int channels, bool rct, T* dst) {
    switch (channels) {
        case 1: return store_row<T, 1>(planes, w, rct, dst);
        case 2: return store_row<T, 2>(planes, w, rct, dst);
        case 3: return store_row<T, 3>(planes, w, rct, dst);
        default: return store_row<T, 4>(planes, w, rct, dst);
    }
}

template <class T>
void encode_impl(ConstImageView image, const DiffOptions& options, std::uint8_t* out) {
    const int w = image.width(), h = image.height(), channels = image.channels();
    const std::size_t n = std::size_t(w);
    const std::size_t plane = n * std::size_t(h);  // W·H
    const bool rct = options.rct && channels >= 3;
    std::vector<T> rows(2 * channels * n + 1, T(0));  // current and previous row, planar
    T* cur = rows.data();
    T* prev = rows.data() + channels * n;  // zero: the row above row 0
    const int candidates = options.fixed ? 1 : kPredictorCount;
    std::vector<T> scratch(std::size_t(candidates) * channels * n + 1);

    std::uint8_t* const ids = out;
    std::uint8_t* const planes = out + h;
    const bool sampled = options.sampled_choice && !options.fixed && w > kSampleMinWidth;
    for (int y = 0; y < h; ++y) {
        load_row<T>(image.row_as<T>(y), w, channels, rct, cur);
        int best = 0;
        if (sampled) {
            // Costs on the sample: columns [s, s + kSampleRun) for s = 0, kSampleStride, ...
            // (column 0 excluded: it has no left neighbour).
            std::uint64_t best_cost = UINT64_MAX;
            for (int i = 0; i < kPredictorCount; ++i) {
                std::uint64_t cost = 0;
                for (int k = 0; k < channels; ++k) {
                    for (int x0 = 0; x0 < w; x0 += kSampleStride) {
                        cost += residual_cost<T>(Predictor(i), cur + k * n, prev + k * n,
                                                 std::max(x0, 1), std::min(x0 + kSampleRun, w));
                    }
                }
                if (cost < best_cost) {
                    best = i;
                    best_cost = cost;
                }
            }
            const Predictor p = Predictor(best);
            ids[y] = std::uint8_t(p);
            for (int k = 0; k < channels; ++k) {
                if constexpr (sizeof(T) == 1) {
                    residual_row<T>(p, cur + k * n, prev + k * n, planes + k * plane + y * n, w);
                } else {
                    T* r = scratch.data();
                    residual_row<T>(p, cur + k * n, prev + k * n, r, w);
                    split_planes(r, n, planes + 2 * k * plane + y * n, plane);
                }
            }
            std::swap(cur, prev);
            continue;
        }
        std::uint64_t best_cost = UINT64_MAX;
        for (int i = 0; i < candidates; ++i) {
            const Predictor p = options.fixed ? *options.fixed : Predictor(i);
            std::uint64_t cost = 0;
            for (int k = 0; k < channels; ++k) {
                cost += residual_row<T>(p, cur + k * n, prev + k * n,
                                        scratch.data() + (std::size_t(i) * channels + k) * n, w);
            }
            if (cost < best_cost) {
                best = i;
                best_cost = cost;
            }
        }
        ids[y] = std::uint8_t(options.fixed ? *options.fixed : Predictor(best));
        const T* res = scratch.data() + std::size_t(best) * channels * n;
        for (int k = 0; k < channels; ++k) {
            const T* r = res + k * n;
            if constexpr (sizeof(T) == 1) {
                if (n != 0) std::memcpy(planes + k * plane + y * n, r, n);
            } else {
                split_planes(r, n, planes + 2 * k * plane + y * n, plane);
            }
        }
        std::swap(cur, prev);
    }
}


template <class T>
void decode_impl(std::span<const std::uint8_t> data, bool rct, ImageView image) {
    const int w = image.width(), h = image.height(), channels = image.channels();
    const std::size_t n = std::size_t(w);
    const std::size_t plane = n * std::size_t(h);
    std::vector<T> rows(2 * channels * n + 1, T(0));
    T* cur = rows.data();
    T* prev = rows.data() + channels * n;
    const std::uint8_t* const ids = data.data();
    const std::uint8_t* const planes = data.data() + h;
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* hi[kMaxChannels] = {};
        const std::uint8_t* lo[kMaxChannels] = {};
        for (int k = 0; k < channels; ++k) {
            if constexpr (sizeof(T) == 1) {
                hi[k] = lo[k] = planes + k * plane + y * n;
            } else {
                hi[k] = planes + 2 * k * plane + y * n;
                lo[k] = hi[k] + plane;
            }
        }
        reconstruct_row<T>(Predictor(ids[y]), channels, hi, lo, prev, cur, n);
        store_row<T>(cur, w, channels, rct, image.row_as<T>(y));
        std::swap(cur, prev);
    }
}

#if defined(__SSE2__)
// ---------------------------------------------------------------------------------------------
// SSE2 decoding of uint8 images with 3 or 4 channels (SSE2 is part of x86-64, so no runtime
// detection is needed; other targets use the scalar loops). A pixel's channels are the four
// 16-bit lanes of one register, so the serial chain through the left neighbour costs one chain
// of single-cycle vector operations per pixel instead of one scalar chain per channel with
// branch-free min/max sequences. The values are exactly the scalar ones: every lane computes
// predictor_value on 0..255 inputs (no 16-bit overflow) and the sum is masked to 8 bits.
// ---------------------------------------------------------------------------------------------

inline __m128i sse2_abs16(__m128i v) { return _mm_max_epi16(v, _mm_sub_epi16(_mm_setzero_si128(), v)); }
// x where mask is 0, y where it is all ones.
inline __m128i sse2_select(__m128i mask, __m128i x, __m128i y) {
    return _mm_xor_si128(x, _mm_and_si128(_mm_xor_si128(x, y), mask));
}

template <Predictor P>
inline __m128i sse2_predict(__m128i a, __m128i b, __m128i c) {
    if constexpr (P == Predictor::none) {
        return _mm_setzero_si128();
    } else if constexpr (P == Predictor::left) {
        return a;
    } else if constexpr (P == Predictor::up) {
        return b;
    } else if constexpr (P == Predictor::average) {
        return _mm_srli_epi16(_mm_add_epi16(a, b), 1);
    } else if constexpr (P == Predictor::paeth) {
        const __m128i pa = sse2_abs16(_mm_sub_epi16(b, c));
        // Terms without `a` first, so that the chain through `a` is as short as it can be.
        const __m128i pb = sse2_abs16(_mm_sub_epi16(a, c));
        const __m128i pc = sse2_abs16(_mm_add_epi16(a, _mm_sub_epi16(b, _mm_add_epi16(c, c))));
        const __m128i bc = sse2_select(_mm_cmpgt_epi16(pb, pc), b, c);  // pb <= pc ? b : c
        const __m128i not_a = _mm_or_si128(_mm_cmpgt_epi16(pa, pb), _mm_cmpgt_epi16(pa, pc));
        return sse2_select(not_a, a, bc);
    } else {
        const __m128i lo = _mm_min_epi16(a, b), hi = _mm_max_epi16(a, b);
        return _mm_min_epi16(_mm_max_epi16(_mm_add_epi16(a, _mm_sub_epi16(b, c)), lo), hi);
    }
}

// A row in three passes: the residual planes transposed to four 16-bit lanes per pixel (and
// unzigzagged) 16 pixels at a time; the serial prediction loop, which then only loads, predicts,
// adds and stores; and the inverse RCT with the interleaved store, 4 pixels at a time. The middle
// loop is the only serial one, and the vector passes keep their work off its chain.

// res[4x + k] = unzigzag(z[k][x]) (lanes k >= C are 0).
template <int C>
void sse2_gather_residuals(const std::uint8_t* const* z, std::int16_t* res, std::size_t n) {
    const __m128i zero = _mm_setzero_si128();
    const __m128i low7 = _mm_set1_epi8(0x7F);
    const __m128i one = _mm_set1_epi8(1);
    auto unzigzag16 = [&](const std::uint8_t* p) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
        const __m128i half = _mm_and_si128(_mm_srli_epi16(v, 1), low7);
        return _mm_xor_si128(half, _mm_cmpeq_epi8(_mm_and_si128(v, one), one));
    };
    std::size_t x = 0;
    for (; x + 16 <= n; x += 16) {
        const __m128i u0 = unzigzag16(z[0] + x), u1 = unzigzag16(z[1] + x),
                      u2 = unzigzag16(z[2] + x);
        const __m128i u3 = C == 4 ? unzigzag16(z[3] + x) : zero;
        const __m128i lo01 = _mm_unpacklo_epi8(u0, u1), hi01 = _mm_unpackhi_epi8(u0, u1);
        const __m128i lo23 = _mm_unpacklo_epi8(u2, u3), hi23 = _mm_unpackhi_epi8(u2, u3);
        const __m128i px[4] = {_mm_unpacklo_epi16(lo01, lo23), _mm_unpackhi_epi16(lo01, lo23),
                               _mm_unpacklo_epi16(hi01, hi23), _mm_unpackhi_epi16(hi01, hi23)};
        auto* out = reinterpret_cast<__m128i*>(res + 4 * x);
        for (int i = 0; i < 4; ++i) {
            _mm_storeu_si128(out + 2 * i, _mm_unpacklo_epi8(px[i], zero));
            _mm_storeu_si128(out + 2 * i + 1, _mm_unpackhi_epi8(px[i], zero));
        }
    }
    for (; x < n; ++x) {
        for (int k = 0; k < 4; ++k) {
            res[4 * x + k] = k < C ? std::int16_t(unzigzag(z[k][x], 8)) : std::int16_t(0);
        }
    }
}

template <Predictor P>
void sse2_reconstruct_row(const std::int16_t* res, const std::int16_t* prev, std::int16_t* cur,
                          std::size_t n) {
    const __m128i mask = _mm_set1_epi16(0xFF);
    __m128i a = _mm_setzero_si128(), c = _mm_setzero_si128();
    for (std::size_t x = 0; x < n; ++x) {
        const __m128i b = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(prev + 4 * x));
        const __m128i r = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(res + 4 * x));
        a = _mm_and_si128(_mm_add_epi16(sse2_predict<P>(a, b, c), r), mask);
        _mm_storel_epi64(reinterpret_cast<__m128i*>(cur + 4 * x), a);
        c = b;
    }
}

void sse2_reconstruct_row(Predictor p, const std::int16_t* res, const std::int16_t* prev,
                          std::int16_t* cur, std::size_t n) {
    with_predictor(p, [&](auto k) { sse2_reconstruct_row<decltype(k)::value>(res, prev, cur, n); });
}

// Two rows at once: row y+1 needs of row y only the pixels above and above-left (no predictor
// looks up-right), so pixel x of row y+1 follows pixel x of row y in the same iteration, and the
// two serial chains overlap: two pixels per chain latency instead of one.
template <Predictor P0, Predictor P1>
void sse2_reconstruct_pair(const std::int16_t* res0, const std::int16_t* res1,
                           const std::int16_t* prev, std::int16_t* cur0, std::int16_t* cur1,
                           std::size_t n) {
    const __m128i mask = _mm_set1_epi16(0xFF);
    __m128i a0 = _mm_setzero_si128(), c0 = _mm_setzero_si128(), a1 = _mm_setzero_si128();
    for (std::size_t x = 0; x < n; ++x) {
        const __m128i b0 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(prev + 4 * x));
        const __m128i r0 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(res0 + 4 * x));
        const __m128i r1 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(res1 + 4 * x));
        const __m128i up_left = a0;  // row y at x − 1 (zero at x = 0)
        a0 = _mm_and_si128(_mm_add_epi16(sse2_predict<P0>(a0, b0, c0), r0), mask);
        _mm_storel_epi64(reinterpret_cast<__m128i*>(cur0 + 4 * x), a0);
        c0 = b0;
        a1 = _mm_and_si128(_mm_add_epi16(sse2_predict<P1>(a1, a0, up_left), r1), mask);
        _mm_storel_epi64(reinterpret_cast<__m128i*>(cur1 + 4 * x), a1);
    }
}

void sse2_reconstruct_pair(Predictor p0, Predictor p1, const std::int16_t* res0,
                           const std::int16_t* res1, const std::int16_t* prev, std::int16_t* cur0,
                           std::int16_t* cur1, std::size_t n) {
    with_predictor(p0, [&](auto k0) {
        with_predictor(p1, [&](auto k1) {
            sse2_reconstruct_pair<decltype(k0)::value, decltype(k1)::value>(res0, res1, prev, cur0, cur1, n);
        });
    });
}

// cur (lanes C0..C3 after the RCT) → interleaved dst: (R, G, B, A) = (C1 + G − 128, G,
// C2 + G − 128, C3) with the RCT, the lanes as they are without.
template <int C>
void sse2_store_row(const std::int16_t* cur, std::uint8_t* dst, std::size_t n, bool rct) {
    const __m128i mask = _mm_set1_epi16(0xFF);
    const __m128i zero = _mm_setzero_si128();
    const __m128i green_lanes = rct ? _mm_setr_epi16(-1, 0, -1, 0, -1, 0, -1, 0) : zero;
    const __m128i offset = rct ? _mm_setr_epi16(-128, 0, -128, 0, -128, 0, -128, 0) : zero;
    auto rgb = [&](__m128i v) {  // two pixels
        if (!rct) return v;
        const __m128i swapped = _mm_shufflehi_epi16(_mm_shufflelo_epi16(v, _MM_SHUFFLE(3, 2, 0, 1)),
                                                    _MM_SHUFFLE(3, 2, 0, 1));
        const __m128i green = _mm_and_si128(_mm_shufflehi_epi16(_mm_shufflelo_epi16(v, 0), 0),
                                            green_lanes);
        return _mm_add_epi16(_mm_add_epi16(swapped, green), offset);
    };
    std::size_t x = 0;
    // For C = 3 each pixel is stored as 4 bytes, the fourth overwritten by the next pixel, so the
    // vector loop stops while a pixel is still to come.
    for (; x + 4 < n || (C == 4 && x + 4 <= n); x += 4) {
        const __m128i v0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(cur + 4 * x));
        const __m128i v1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(cur + 4 * x + 8));
        const __m128i bytes = _mm_packus_epi16(_mm_and_si128(rgb(v0), mask),
                                               _mm_and_si128(rgb(v1), mask));
        if constexpr (C == 4) {
            _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + 4 * x), bytes);
        } else {
            std::uint32_t px[4];
            std::memcpy(px, &bytes, 16);
            for (int i = 0; i < 4; ++i) std::memcpy(dst + 3 * (x + std::size_t(i)), &px[i], 4);
        }
    }
    for (; x < n; ++x) {
        const std::uint32_t c0 = std::uint32_t(cur[4 * x]), c1 = std::uint32_t(cur[4 * x + 1]),
                            c2 = std::uint32_t(cur[4 * x + 2]);
        dst[x * C + 0] = std::uint8_t(rct ? c1 + c0 - 128 : c0);
        dst[x * C + 1] = std::uint8_t(rct ? c0 : c1);
        dst[x * C + 2] = std::uint8_t(rct ? c2 + c0 - 128 : c2);
        if constexpr (C == 4) dst[x * C + 3] = std::uint8_t(cur[4 * x + 3]);
    }
}

template <int C>
void sse2_decode_rows(std::span<const std::uint8_t> data, bool rct, ImageView image) {
    const int w = image.width(), h = image.height();
    const std::size_t n = std::size_t(w);
    const std::size_t plane = n * std::size_t(h);
    // Two residual rows, two current rows and the previous row (zero above row 0).
    std::vector<std::int16_t> rows(5 * 4 * n, 0);
    std::int16_t* res0 = rows.data();
    std::int16_t* res1 = res0 + 4 * n;
    std::int16_t* cur0 = res1 + 4 * n;
    std::int16_t* cur1 = cur0 + 4 * n;
    std::int16_t* prev = cur1 + 4 * n;
    const std::uint8_t* const ids = data.data();
    const std::uint8_t* const planes = data.data() + h;
    auto gather = [&](int y, std::int16_t* res) {
        const std::uint8_t* z[4] = {};
        for (int k = 0; k < C; ++k) z[k] = planes + k * plane + std::size_t(y) * n;
        sse2_gather_residuals<C>(z, res, n);
    };
    int y = 0;
    for (; y + 1 < h; y += 2) {
        gather(y, res0);
        gather(y + 1, res1);
        sse2_reconstruct_pair(Predictor(ids[y]), Predictor(ids[y + 1]), res0, res1, prev, cur0,
                              cur1, n);
        sse2_store_row<C>(cur0, image.row_as<std::uint8_t>(y), n, rct);
        sse2_store_row<C>(cur1, image.row_as<std::uint8_t>(y + 1), n, rct);
        std::swap(cur1, prev);
    }
    if (y < h) {
        gather(y, res0);
        sse2_reconstruct_row(Predictor(ids[y]), res0, prev, cur0, n);
        sse2_store_row<C>(cur0, image.row_as<std::uint8_t>(y), n, rct);
    }
}
#endif  // __SSE2__

[[gnu::cold]] Error corrupt_at(std::size_t at, std::string message) {
    Error e = make_error(ErrorKind::corrupt_data, std::move(message));
    e.offset = at;
    return e;
}

}  // namespace

std::string_view to_string(Predictor p) {
    switch (p) {
        case Predictor::none: return "none";
        case Predictor::left: return "left";
        case Predictor::up: return "up";
        case Predictor::average: return "average";
        case Predictor::paeth: return "paeth";
        case Predictor::med: return "med";
    }
    return "invalid";
}

std::optional<Predictor> parse_predictor(std::string_view name) {
    for (int i = 0; i < kPredictorCount; ++i) {
        if (to_string(Predictor(i)) == name) return Predictor(i);
    }
    return std::nullopt;
}

Result<std::size_t> diff_encoded_size(int width, int height, int channels, SampleType type,
                                      const ImageLimits& limits) {
    if (width < 0 || height < 0) {
        return make_error(ErrorKind::invalid_argument, "negative image dimensions " +
                                                           std::to_string(width) + "x" +
                                                           std::to_string(height));
    }
    if (type != SampleType::uint8 && type != SampleType::uint16) {
        return make_error(ErrorKind::invalid_argument,
                          "difference coding needs uint8 or uint16 samples, not " +
                              std::string(to_string(type)));
    }
    auto bytes = checked_image_bytes(std::uint64_t(width), std::uint64_t(height), channels, type,
                                     limits);
    if (!bytes) return bytes.error();
    auto total = checked_add(*bytes, std::size_t(height));
    if (!total) return make_error(ErrorKind::limit_exceeded, "encoded size overflows");
    return *total;
}

std::vector<std::uint8_t> diff_encode(ConstImageView image, const DiffOptions& options) {
    const int channels = image.channels();
    if (channels < 1 || channels > kMaxChannels) return {};
    if (options.fixed && std::uint8_t(*options.fixed) >= kPredictorCount) return {};
    const std::size_t s = sample_bytes(image.type());
    if (image.type() != SampleType::uint8 && image.type() != SampleType::uint16) return {};
    const std::size_t total = std::size_t(image.height()) +
                              std::size_t(image.width()) * image.height() * channels * s;
    std::vector<std::uint8_t> out(total);
    if (image.type() == SampleType::uint8) {
        encode_impl<std::uint8_t>(image, options, out.data());
    } else {
        encode_impl<std::uint16_t>(image, options, out.data());
    }
    return out;
}

Result<Image> diff_decode(std::span<const std::uint8_t> data, int width, int height,
                          int channels, SampleType type, const DiffOptions& options,
                          const ImageLimits& limits) {
    auto expected = diff_encoded_size(width, height, channels, type, limits);
    if (!expected) return expected.error();
    if (data.size() < *expected) {
        return corrupt_at(data.size(),
                          "truncated at byte " + std::to_string(data.size()) +
                              ": difference-coded data of a " + std::to_string(width) + "x" +
                              std::to_string(height) + " " + std::to_string(channels) +
                              "-channel " + std::string(to_string(type)) + " image needs " +
                              std::to_string(*expected) + " bytes");
    }
    if (data.size() > *expected) {
        return corrupt_at(*expected, std::to_string(data.size() - *expected) +
                                         " trailing bytes after the " +
                                         std::to_string(*expected) +
                                         " bytes of difference-coded data, at byte " +
                                         std::to_string(*expected));
    }
    for (int y = 0; y < height; ++y) {
        if (data[std::size_t(y)] >= kPredictorCount) {
            return corrupt_at(std::size_t(y), "unknown predictor id " +
                                                  std::to_string(data[std::size_t(y)]) +
                                                  " for row " + std::to_string(y) +
                                                  " at byte " + std::to_string(y));
        }
    }
    auto image = Image::create(width, height, channels, type, ColorSpace::unknown, limits);
    if (!image) return image.error();
    const bool rct = options.rct && channels >= 3;
    if (type == SampleType::uint8) {
#if defined(__SSE2__)
        if (channels >= 3 && !options.scalar_decode) {
            if (channels == 3) sse2_decode_rows<3>(data, rct, image->view());
            else sse2_decode_rows<4>(data, rct, image->view());
            return image;
        }
#endif
        decode_impl<std::uint8_t>(data, rct, image->view());
    } else {
        decode_impl<std::uint16_t>(data, rct, image->view());
    }
    return image;
}

}  // namespace imgtool::codec
