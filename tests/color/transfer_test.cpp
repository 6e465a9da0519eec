// Transfer functions: exact constants, continuity at the knee, inverses, out-of-range values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "color/transfer.hpp"

namespace imgtool::color {
namespace {

TEST(Transfer, SrgbIsContinuousAtTheKnee) {
    // Both pieces meet at the knee: 12.92 · 0.0031308 vs 1.055 · 0.0031308^(1/2.4) − 0.055.
    const double lo = kSrgbSlope * kSrgbEncodeKnee;
    const double hi = kSrgbScale * std::pow(kSrgbEncodeKnee, 1 / kSrgbExponent) - kSrgbOffset;
    EXPECT_NEAR(lo, hi, 1e-7);
    EXPECT_NEAR(srgb_encode(std::nextafter(kSrgbEncodeKnee, 1.0)), srgb_encode(kSrgbEncodeKnee), 1e-7);
    EXPECT_NEAR(srgb_decode(std::nextafter(kSrgbDecodeKnee, 1.0)), srgb_decode(kSrgbDecodeKnee), 1e-8);
    EXPECT_DOUBLE_EQ(srgb_decode(kSrgbDecodeKnee), kSrgbDecodeKnee / 12.92);
    // Rec.709 with BT.2020's exact constants: value and slope continuous at β.
    const double b = kRec709Beta, h = 1e-9;
    EXPECT_NEAR(4.5 * b, kRec709Alpha * std::pow(b, 0.45) - (kRec709Alpha - 1), 1e-12);
    EXPECT_NEAR((rec709_encode(b + h) - rec709_encode(b)) / h, 4.5, 1e-5);
    // The rounded BT.709 constants would leave a step of 2.5e-4 at L = 0.018.
    EXPECT_NEAR(1.099 * std::pow(0.018, 0.45) - 0.099 - 4.5 * 0.018, 2.48e-4, 1e-6);
}

TEST(Transfer, InversesInDoubleAndFloat) {
    for (int i = 0; i <= 1000; ++i) {
        const double x = i / 1000.0;
        EXPECT_NEAR(srgb_decode(srgb_encode(x)), x, 1e-12);
        EXPECT_NEAR(rec709_decode(rec709_encode(x)), x, 1e-12);
        for (Transfer t : {Transfer::linear(), Transfer::srgb(), Transfer::rec709(),
                           Transfer::pure_gamma(2.2), Transfer::pure_gamma(563.0 / 256)})
            EXPECT_NEAR(decode(t, encode(t, x)), x, 1e-12) << to_string(t.kind);
        const float xf = float(x);
        EXPECT_NEAR(srgb_decode(srgb_encode(xf)), xf, 1e-6f);
        EXPECT_NEAR(srgb_encode(xf), float(srgb_encode(x)), 1e-6f);
    }
    EXPECT_NEAR(srgb_encode(1.0), 1.0, 1e-15);
    EXPECT_NEAR(srgb_decode(1.0), 1.0, 1e-15);
}

TEST(Transfer, StressOutOfRangeNanAndInfinity) {
    // Odd extension below zero; the same formula above one.
    EXPECT_DOUBLE_EQ(srgb_encode(-0.5), -srgb_encode(0.5));
    EXPECT_DOUBLE_EQ(srgb_decode(-0.5), -srgb_decode(0.5));
    EXPECT_NEAR(srgb_decode(srgb_encode(-0.25)), -0.25, 1e-12);
    EXPECT_NEAR(srgb_decode(srgb_encode(4.0)), 4.0, 1e-12);
    EXPECT_GT(srgb_encode(2.0), 1.0);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(std::isnan(srgb_encode(nan)));
    EXPECT_TRUE(std::isnan(srgb_decode(nan)));
    EXPECT_TRUE(std::isnan(srgb_encode(float(nan))));
    EXPECT_EQ(srgb_encode(inf), inf);
    EXPECT_EQ(srgb_decode(-inf), -inf);
    EXPECT_EQ(rec709_encode(inf), inf);
    EXPECT_EQ(decode(Transfer::pure_gamma(2.2), -inf), -inf);
}

// The renderer's curve (film output, texture decoding): the same values inside (0, 1), exactly 0
// and 1 outside, NaN → 0. It replaced render/scene/texture.cpp's private copy, whose formula it equals.
TEST(Transfer, SrgbClampedIsTheCurveLimitedToZeroOne) {
    for (int i = 1; i < 4096; ++i) {
        const double x = i / 4096.0;
        EXPECT_EQ(srgb_encode_clamped(x), srgb_encode(x)) << x;
        EXPECT_EQ(srgb_decode_clamped(x), srgb_decode(x)) << x;
        // The former private copy, written out: bit-identical.
        const double copy = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
        EXPECT_EQ(srgb_encode_clamped(x), copy) << x;
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (double v : {0.0, -0.0, -0.5, -inf, nan}) {
        EXPECT_EQ(srgb_encode_clamped(v), 0.0) << v;
        EXPECT_EQ(srgb_decode_clamped(v), 0.0) << v;
    }
    for (double v : {1.0, 1.5, inf}) {
        EXPECT_EQ(srgb_encode_clamped(v), 1.0) << v;
        EXPECT_EQ(srgb_decode_clamped(v), 1.0) << v;
    }
}

TEST(Transfer, Srgb8Table) {
    const float* t = srgb8_to_linear_table();
    const double* d = srgb8_to_linear_table_f64();
    EXPECT_EQ(t[0], 0.0f);
    EXPECT_EQ(d[255], srgb_decode(1.0));
    EXPECT_DOUBLE_EQ(d[10], 10 / 255.0 / 12.92);  // 10/255 = 0.0392 is below the 0.04045 knee
    for (int i = 1; i < 256; ++i) EXPECT_GT(t[i], t[i - 1]);
}

}  // namespace
}  // namespace imgtool::color
