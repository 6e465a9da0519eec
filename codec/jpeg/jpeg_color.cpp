// JFIF colour conversion and chroma resampling; see jpeg_color.hpp.
#include "codec/jpeg/detail/jpeg_color.hpp"

#include <algorithm>
#include <array>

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

__attribute__((target("avx2"))) void rgb_to_ycbcr_avx2(const std::uint8_t* rgb, int width,
                                                       std::uint8_t* y, std::uint8_t* cb,
                                                       std::uint8_t* cr) {
    rgb_to_ycbcr_body(rgb, width, y, cb, cr);
}

__attribute__((target("avx2"))) void ycbcr_to_rgb_avx2(const std::uint8_t* y, const std::uint8_t* cb,
                                                       const std::uint8_t* cr, int width,
                                                       std::uint8_t* rgb) {
    ycbcr_to_rgb_body(y, cb, cr, width, rgb);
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

void downsample_h2v1(const std::uint8_t* in, int out_width, std::uint8_t* out) {
    for (int i = 0; i < out_width; ++i) {
        out[i] = static_cast<std::uint8_t>((in[2 * i] + in[2 * i + 1] + (i & 1)) >> 1);
    }
}

void downsample_h2v2(const std::uint8_t* in0, const std::uint8_t* in1, int out_width,
                     std::uint8_t* out) {
    for (int i = 0; i < out_width; ++i) {
        out[i] = static_cast<std::uint8_t>(
            (in0[2 * i] + in0[2 * i + 1] + in1[2 * i] + in1[2 * i + 1] + 1 + (i & 1)) >> 2);
    }
}

void upsample_h2v1_fancy(const std::uint8_t* in, int width, std::uint8_t* out) {
    // First column: the left output has no left neighbour and copies the input.
    out[0] = in[0];
    out[1] = static_cast<std::uint8_t>((in[0] * 3 + in[1] + 2) >> 2);
    for (int i = 1; i < width - 1; ++i) {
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

__attribute__((target("avx2"))) void h2v2_interior_avx2(const std::uint8_t* near,
                                                        const std::uint8_t* far, int width,
                                                        std::uint8_t* out) {
    h2v2_interior(near, far, width, out);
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
