// The course's device models (CMY, CMYK, HLS, HSV, YCbCr), pixel packings, and conversion of
// values between every pair of named models.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "color/model_registry.hpp"
#include "color/device_models.hpp"

namespace imgtool::color {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_near3(const Vec3& a, const Vec3& b, double tol, const std::string& what) {
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(a[std::size_t(k)], b[std::size_t(k)], tol) << what << " component " << k;
}

TEST(ColorModels, CourseDefinitions) {
    expect_near3(rgb_to_cmy({1, 0.25, 0}), {0, 0.75, 1}, 0, "CMY = 1 - RGB");
    const auto k = rgb_to_cmyk({0.2, 0.4, 0.6});
    EXPECT_NEAR(k[3], 0.4, 1e-15);  // K = min(C, M, Y) = 1 - 0.6
    EXPECT_NEAR(k[0], 0.4, 1e-15);
    EXPECT_NEAR(k[2], 0.0, 1e-15);
    const auto half = rgb_to_cmyk({0.2, 0.4, 0.6}, 0.5);
    EXPECT_NEAR(half[3], 0.2, 1e-15);
    // HLS: H = 0 red, 120 green, 240 blue; S = 0 grey; L = 0 black, L = 1 white.
    EXPECT_NEAR(rgb_to_hls({1, 0, 0})[0], 0, 0);
    EXPECT_NEAR(rgb_to_hls({0, 1, 0})[0], 120, 1e-12);
    EXPECT_NEAR(rgb_to_hls({0, 0, 1})[0], 240, 1e-12);
    expect_near3(rgb_to_hls({0.3, 0.3, 0.3}), {0, 0.3, 0}, 1e-15, "grey");
    expect_near3(rgb_to_hls({0, 0, 0}), {0, 0, 0}, 0, "black");
    expect_near3(rgb_to_hls({1, 1, 1}), {0, 1, 0}, 0, "white");
    expect_near3(rgb_to_hls({1, 128 / 255.0, 0}), {30.117647058823529, 0.5, 1}, 1e-12, "orange");
    expect_near3(rgb_to_hsv({1, 128 / 255.0, 0}), {30.117647058823529, 1, 1}, 1e-12, "orange");
    expect_near3(hls_to_rgb({0, 0, 0.7}), {0, 0, 0}, 0, "L = 0 is black for any S");
    expect_near3(hls_to_rgb({200, 1, 0.7}), {1, 1, 1}, 1e-15, "L = 1 is white for any S");
    expect_near3(hsv_to_rgb({77, 0, 0.4}), {0.4, 0.4, 0.4}, 1e-15, "S = 0 is grey");
    // JFIF YCbCr (T.871 eq. 3, scaled to [0, 1]): pure red has Cr = 0.5.
    expect_near3(rgb_to_ycbcr({1, 0, 0}, kBt601), {0.299, -0.168736, 0.5}, 1e-6, "red 601");
    expect_near3(rgb_to_ycbcr({0, 0, 1}, kBt709), {0.0722, 0.5, -0.045847}, 1e-6, "blue 709");
}

TEST(ColorModels, StressHueNear0And360) {
    // A red with a tiny blue excess has hue just below 360, never 360 itself.
    const double h = rgb_to_hls({1, 0, 1e-13})[0];
    EXPECT_LT(h, 360);
    EXPECT_GT(h, 359.9);
    EXPECT_EQ(rgb_to_hsv({1, 1e-13, 0})[0] < 1e-9, true);
    // Hue arguments wrap: 360 and 720 are red, -120 is blue.
    expect_near3(hls_to_rgb({360, 0.5, 1}), {1, 0, 0}, 1e-15, "360");
    expect_near3(hls_to_rgb({720, 0.5, 1}), {1, 0, 0}, 1e-15, "720");
    expect_near3(hsv_to_rgb({-120, 1, 1}), {0, 0, 1}, 1e-15, "-120");
    expect_near3(hls_to_rgb({359.999999, 0.5, 1}), {1, 0, 1.6666e-8}, 1e-10, "just below 360");
}

TEST(ColorModels, StressOutOfRangeNanAndInf) {
    // HLS/HSV clamp to the RGB cube; the linear models pass values through.
    expect_near3(rgb_to_hls({1.5, -0.5, 0}), rgb_to_hls({1, 0, 0}), 0, "clamped");
    expect_near3(rgb_to_hsv({kInf, 0, -kInf}), rgb_to_hsv({1, 0, 0}), 0, "inf clamps");
    for (double c : rgb_to_hls({kNaN, 0.5, 0.5})) EXPECT_TRUE(std::isnan(c));
    for (double c : hsv_to_rgb({10, kNaN, 0.5})) EXPECT_TRUE(std::isnan(c));
    expect_near3(cmy_to_rgb(rgb_to_cmy({-0.25, 1.5, 0.5})), {-0.25, 1.5, 0.5}, 1e-15, "cmy");
    expect_near3(ycbcr_to_rgb(rgb_to_ycbcr({-0.25, 1.5, 0.5}, kBt601), kBt601), {-0.25, 1.5, 0.5},
                 1e-15, "ycbcr");
    EXPECT_TRUE(std::isnan(rgb_to_cmy({kNaN, 0, 0})[0]));
}

TEST(ColorModels, RoundTripsOnRandomValues) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 20000; ++i) {
        const Vec3 rgb{u(rng), u(rng), u(rng)};
        expect_near3(hls_to_rgb(rgb_to_hls(rgb)), rgb, 1e-12, "hls");
        expect_near3(hsv_to_rgb(rgb_to_hsv(rgb)), rgb, 1e-12, "hsv");
        expect_near3(cmyk_to_rgb(rgb_to_cmyk(rgb, u(rng))), rgb, 1e-12, "cmyk");
        expect_near3(ycbcr_to_rgb(rgb_to_ycbcr(rgb, kBt709), kBt709), rgb, 1e-12, "ycbcr709");
    }
}

// Every named model: RGB -> model -> RGB to 1e-12, and to 1e-6 in linear light when the
// model's value is stored as float in between (float storage of hue in degrees, or of XYZ, costs
// up to 2e-6 after the sRGB curve's slope of 12.92 near black, so the float check is linear).
TEST(ColorModel, EveryModelRoundTrips) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.001, 0.999);
    const ModelOptions opt;
    for (const ColorModelInfo& m : color_models()) {
        if (m.id == ColorModel::srgb8 || m.components == 1) continue;  // quantized: below
        for (int i = 0; i < 2000; ++i) {
            const Vec3 rgb{u(rng), u(rng), u(rng)};
            const Vec3 xyz = *to_xyz({{rgb[0], rgb[1], rgb[2], 0}, 3}, ColorModel::srgb, opt);
            const ConvertedColor there = from_xyz(xyz, m.id, opt);
            auto back = convert_color(there.value, m.id, ColorModel::srgb, opt);
            ASSERT_TRUE(back.ok()) << m.name;
            expect_near3({back->value.v[0], back->value.v[1], back->value.v[2]}, rgb, 1e-12,
                         std::string(m.name));
            ColorValue f = there.value;
            for (double& c : f.v) c = double(float(c));
            auto backf = convert_color(f, m.id, ColorModel::linear_srgb, opt);
            auto lin = convert_color({{rgb[0], rgb[1], rgb[2], 0}, 3}, ColorModel::srgb,
                                     ColorModel::linear_srgb, opt);
            expect_near3({backf->value.v[0], backf->value.v[1], backf->value.v[2]},
                         {lin->value.v[0], lin->value.v[1], lin->value.v[2]}, 1e-6,
                         std::string(m.name) + " via float");
        }
    }
}

TEST(ColorModel, NamesAndErrors) {
    EXPECT_EQ(color_models().size(), 21u);
    for (const ColorModelInfo& m : color_models()) {
        ASSERT_TRUE(parse_color_model(m.name));
        EXPECT_EQ(*parse_color_model(m.name), m.id);
        EXPECT_EQ(&model_info(m.id), &m);
    }
    EXPECT_FALSE(parse_color_model("HSV"));
    EXPECT_FALSE(convert_color({{1, 2, 3, 0}, 3}, ColorModel::cmyk, ColorModel::srgb).ok());
    EXPECT_FALSE(convert_color({{70000, 0, 0, 0}, 1}, ColorModel::rgb565, ColorModel::srgb).ok());
    EXPECT_FALSE(convert_color({{1.5, 0, 0, 0}, 1}, ColorModel::rgb565, ColorModel::srgb).ok());
    EXPECT_FALSE(convert_color({{40000, 0, 0, 0}, 1}, ColorModel::rgb555, ColorModel::srgb).ok());
}

TEST(ColorModel, QueryExample) {
    // imgtool color 255,128,0 --from srgb8 --to hls,hsv,rgb565,cmyk
    const ColorValue orange{{255, 128, 0, 0}, 3};
    auto hls = convert_color(orange, ColorModel::srgb8, ColorModel::hls);
    expect_near3({hls->value.v[0], hls->value.v[1], hls->value.v[2]}, {30.1176470588, 0.5, 1}, 1e-9, "hls");
    auto p = convert_color(orange, ColorModel::srgb8, ColorModel::rgb565);
    EXPECT_EQ(p->value.v[0], double(31 << 11 | 32 << 5 | 0));  // 128·63/255 = 31.6 -> 32
    auto k = convert_color(orange, ColorModel::srgb8, ColorModel::cmyk);
    EXPECT_NEAR(k->value.v[1], 127 / 255.0, 1e-12);
    EXPECT_NEAR(k->value.v[3], 0, 1e-12);
    auto back = convert_color(orange, ColorModel::srgb8, ColorModel::srgb8);
    EXPECT_EQ(back->value.v[1], 128);
    // Saturated sRGB green is inside P3 and Rec.2020 but P3 green is outside sRGB.
    auto in_p3 = convert_color({{0, 1, 0, 0}, 3}, ColorModel::srgb, ColorModel::p3);
    EXPECT_TRUE(in_p3->in_gamut);
    auto out = convert_color({{0, 1, 0, 0}, 3}, ColorModel::p3, ColorModel::srgb);
    EXPECT_FALSE(out->in_gamut);
    EXPECT_LT(out->value.v[0], 0);  // reported unclipped for float sRGB
    auto out8 = convert_color({{0, 1, 0, 0}, 3}, ColorModel::p3, ColorModel::srgb8);
    EXPECT_FALSE(out8->in_gamut);
    EXPECT_EQ(out8->value.v[0], 0);  // clipped for 8-bit
}

TEST(Packing, Rgb565And555) {
    EXPECT_EQ(pack_rgb565(255, 255, 255), 0xFFFF);
    EXPECT_EQ(pack_rgb565(0, 0, 0), 0);
    EXPECT_EQ(pack_rgb555(255, 255, 255), 0x7FFF);
    // Every 16-bit value survives unpack -> pack (bit replication is exact on the levels).
    for (unsigned v = 0; v < 65536; ++v) {
        const auto c = unpack_rgb565(std::uint16_t(v));
        ASSERT_EQ(pack_rgb565(c[0], c[1], c[2]), v);
    }
    for (unsigned v = 0; v < 32768; ++v) {
        const auto c = unpack_rgb555(std::uint16_t(v));
        ASSERT_EQ(pack_rgb555(c[0], c[1], c[2]), v);
    }
    // Pack rounds to the nearest level: error of a round trip ≤ half a level (255/31/2 ≈ 4.1).
    for (int r = 0; r < 256; ++r) {
        const auto c = unpack_rgb565(pack_rgb565(std::uint8_t(r), std::uint8_t(r), std::uint8_t(r)));
        EXPECT_LE(std::abs(c[0] - r), 4) << r;
        EXPECT_LE(std::abs(c[1] - r), 2) << r;
    }
    EXPECT_EQ(unpack_rgb565(31 << 11)[0], 255);
    EXPECT_EQ(unpack_rgb565(16 << 11)[0], 132);  // 10000b -> 10000100b
}

TEST(Packing, Rgba8888StraightAndPremultiplied) {
    EXPECT_EQ(pack_rgba8888(0x12, 0x34, 0x56, 0x78), 0x12345678u);
    const auto c = unpack_rgba8888(0x12345678u);
    EXPECT_EQ(c[0], 0x12);
    EXPECT_EQ(c[3], 0x78);
    EXPECT_EQ(premultiply({200, 100, 50, 255}), (std::array<std::uint8_t, 4>{200, 100, 50, 255}));
    EXPECT_EQ(premultiply({200, 100, 51, 128}), (std::array<std::uint8_t, 4>{100, 50, 26, 128}));
    EXPECT_EQ(unpremultiply({1, 2, 3, 0}), (std::array<std::uint8_t, 4>{0, 0, 0, 0}));
    for (int a = 1; a < 256; ++a)
        for (int v = 0; v < 256; v += 5) {
            const auto back = unpremultiply(premultiply({std::uint8_t(v), 0, 0, std::uint8_t(a)}));
            // Premultiplying keeps ~a levels: the error bound is half a step of 255/a.
            EXPECT_LE(std::abs(back[0] - v), int(std::ceil(127.5 / a))) << v << " a=" << a;
        }
}

}  // namespace
}  // namespace imgtool::color
