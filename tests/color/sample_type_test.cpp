// Sample conversions: the documented rounding at edge values, NaN and out-of-range floats.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "color/core/sample_type.hpp"

namespace imgtool {
namespace {

TEST(SampleType, NamesRoundTrip) {
    for (SampleType t : {SampleType::uint8, SampleType::uint16, SampleType::float32}) {
        EXPECT_EQ(parse_sample_type(to_string(t)), t);
    }
    EXPECT_EQ(parse_sample_type("u16"), SampleType::uint16);
    EXPECT_FALSE(parse_sample_type("int8").has_value());
    EXPECT_EQ(sample_bytes(SampleType::uint16), 2u);
    EXPECT_EQ(sample_peak(SampleType::uint16), 65535.0);
}

TEST(SampleType, Uint8ToFloatAndBackIsExactForAll256Values) {
    for (int v = 0; v < 256; ++v) {
        float f = u8_to_float(std::uint8_t(v));
        EXPECT_FLOAT_EQ(f, v / 255.0f);
        EXPECT_EQ(float_to_u8(f), v) << v;
    }
}

TEST(SampleType, Uint16ToFloatAndBackIsExactForAllValues) {
    for (int v = 0; v < 65536; ++v) {
        ASSERT_EQ(float_to_u16(u16_to_float(std::uint16_t(v))), v) << v;
    }
}

TEST(SampleType, FloatToIntegerClampsAndRoundsHalfUp) {
    EXPECT_EQ(float_to_u8(0.0f), 0);
    EXPECT_EQ(float_to_u8(1.0f), 255);
    EXPECT_EQ(float_to_u8(-0.5f), 0);
    EXPECT_EQ(float_to_u8(7.0f), 255);
    EXPECT_EQ(float_to_u8(std::numeric_limits<float>::infinity()), 255);
    EXPECT_EQ(float_to_u8(-std::numeric_limits<float>::infinity()), 0);
    EXPECT_EQ(float_to_u8(std::numeric_limits<float>::quiet_NaN()), 0);
    EXPECT_EQ(float_to_u16(std::numeric_limits<float>::quiet_NaN()), 0);
    EXPECT_EQ(float_to_u16(2.0f), 65535);
    EXPECT_EQ(float_to_u16(-1e-9f), 0);
    // Exactly half-way: 0.5·255 = 127.5 -> 128 and 0.5·65535 = 32767.5 -> 32768 (half up).
    EXPECT_EQ(float_to_u8(0.5f), 128);
    EXPECT_EQ(float_to_u16(0.5f), 32768);
    // 0.25·255 = 63.75 -> 64; 0.75·255 = 191.25 -> 191.
    EXPECT_EQ(float_to_u8(0.25f), 64);
    EXPECT_EQ(float_to_u8(0.75f), 191);
    EXPECT_EQ(float_to_u8(std::numeric_limits<float>::denorm_min()), 0);
    EXPECT_EQ(float_to_u8(std::nextafter(1.0f, 0.0f)), 255);
}

TEST(SampleType, FloatToIntegerMatchesTheRuleOnEveryHalfStep) {
    // Around each k + 1/2 the result flips from k to k + 1: check the float just below and at
    // or above the half-way value, computed in double as the rule says.
    for (int k = 0; k < 255; ++k) {
        const double half = (k + 0.5) / 255.0;
        const float at_or_above = std::nextafter(float(half), 1.0f);
        const float below = std::nextafter(float(half), 0.0f);
        EXPECT_EQ(float_to_u8(at_or_above), k + 1) << k;
        EXPECT_EQ(float_to_u8(below), k) << k;
    }
    for (int k = 0; k < 65535; k += 97) {
        const double half = (k + 0.5) / 65535.0;
        EXPECT_EQ(float_to_u16(std::nextafter(float(half), 1.0f)), k + 1) << k;
        EXPECT_EQ(float_to_u16(std::nextafter(float(half), 0.0f)), k) << k;
    }
}

TEST(SampleType, IntegerWideningAndNarrowing) {
    EXPECT_EQ(u8_to_u16(0), 0);
    EXPECT_EQ(u8_to_u16(1), 257);
    EXPECT_EQ(u8_to_u16(255), 65535);
    for (int v = 0; v < 256; ++v) EXPECT_EQ(u16_to_u8(u8_to_u16(std::uint8_t(v))), v);
    // u16 -> u8 is floor(v·255/65535 + 1/2): check against double arithmetic for every value.
    for (int v = 0; v < 65536; ++v) {
        int expected = int(std::floor(v * 255.0 / 65535.0 + 0.5));
        ASSERT_EQ(u16_to_u8(std::uint16_t(v)), expected) << v;
    }
    EXPECT_EQ(u16_to_u8(128), 0);    // 0.498 -> 0
    EXPECT_EQ(u16_to_u8(129), 1);    // 0.502 -> 1
    EXPECT_EQ(u16_to_u8(65535), 255);
}

}  // namespace
}  // namespace imgtool
