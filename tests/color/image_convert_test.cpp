// Whole-image conversions: sample types (round trips, clamping) and channel layouts (luma,
// alpha handling).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "color/core/image_convert.hpp"
#include "test_util.hpp"

namespace imgtool {
namespace {

using test::make_pattern;
using test::sample_at;
using test::set_sample;

TEST(ImageConvert, IntegerToFloatAndBackIsLosslessForEveryLayout) {
    for (SampleType t : {SampleType::uint8, SampleType::uint16}) {
        for (int c = 1; c <= 4; ++c) {
            Image src = make_pattern(13, 5, c, t, 7);
            auto f = convert_type(src.view(), SampleType::float32);
            ASSERT_TRUE(f.ok());
            auto back = convert_type(f->view(), t);
            ASSERT_TRUE(back.ok());
            EXPECT_TRUE(same_pixels(src.view(), back->view())) << to_string(t) << " " << c;
        }
    }
}

TEST(ImageConvert, Uint8ToUint16AndBackIsLossless) {
    Image src = make_pattern(17, 3, 3, SampleType::uint8, 3);
    auto wide = convert_type(src.view(), SampleType::uint16);
    ASSERT_TRUE(wide.ok());
    EXPECT_EQ(sample_at(wide->view(), 4, 1, 2), sample_at(src.view(), 4, 1, 2) * 257);
    auto back = convert_type(wide->view(), SampleType::uint8);
    ASSERT_TRUE(back.ok());
    EXPECT_TRUE(same_pixels(src.view(), back->view()));
}

TEST(ImageConvert, StressFloatOutOfRangeAndNaNClampWithoutWraparound) {
    auto img = Image::create(6, 1, 1, SampleType::float32);
    ASSERT_TRUE(img.ok());
    const float values[] = {-3.0f, 1.5f, std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(), 0.5f, 1.0f};
    for (int x = 0; x < 6; ++x) img->row_as<float>(0)[x] = values[x];
    auto u8 = convert_type(img->view(), SampleType::uint8);
    auto u16 = convert_type(img->view(), SampleType::uint16);
    ASSERT_TRUE(u8.ok());
    ASSERT_TRUE(u16.ok());
    const double e8[] = {0, 255, 0, 255, 128, 255};
    const double e16[] = {0, 65535, 0, 65535, 32768, 65535};
    for (int x = 0; x < 6; ++x) {
        EXPECT_EQ(sample_at(u8->view(), x, 0, 0), e8[x]) << x;
        EXPECT_EQ(sample_at(u16->view(), x, 0, 0), e16[x]) << x;
    }
}

TEST(ImageConvert, RgbToGrayIsBt601Luma) {
    auto img = Image::create(3, 1, 3, SampleType::uint8);
    ASSERT_TRUE(img.ok());
    const int px[3][3] = {{255, 0, 0}, {0, 255, 0}, {10, 20, 30}};
    for (int x = 0; x < 3; ++x)
        for (int c = 0; c < 3; ++c) set_sample(img->view(), x, 0, c, px[x][c]);
    auto gray = convert_channels(img->view(), 1);
    ASSERT_TRUE(gray.ok());
    EXPECT_EQ(sample_at(gray->view(), 0, 0, 0), 76);   // 0.299·255 = 76.245
    EXPECT_EQ(sample_at(gray->view(), 1, 0, 0), 150);  // 0.587·255 = 149.685
    EXPECT_EQ(sample_at(gray->view(), 2, 0, 0), 18);   // 2.99 + 11.74 + 3.42 = 18.15
}

TEST(ImageConvert, GrayToRgbReplicatesAndAlphaIsKeptAddedOrDropped) {
    Image ga = make_pattern(4, 4, 2, SampleType::uint16, 5);
    auto rgba = convert_channels(ga.view(), 4);
    ASSERT_TRUE(rgba.ok());
    for (int c = 0; c < 3; ++c)
        EXPECT_EQ(sample_at(rgba->view(), 2, 3, c), sample_at(ga.view(), 2, 3, 0));
    EXPECT_EQ(sample_at(rgba->view(), 2, 3, 3), sample_at(ga.view(), 2, 3, 1));

    Image rgb = make_pattern(4, 4, 3, SampleType::float32, 5);
    auto with_alpha = convert_channels(rgb.view(), 4);
    ASSERT_TRUE(with_alpha.ok());
    EXPECT_EQ(sample_at(with_alpha->view(), 1, 1, 3), 1.0);  // opaque
    auto dropped = convert_channels(with_alpha->view(), 3);
    ASSERT_TRUE(dropped.ok());
    EXPECT_TRUE(same_pixels(rgb.view(), dropped->view()));
}

TEST(ImageConvert, CombinedConversionRoundsLumaOnce) {
    // RGB float -> gray uint8 computes luma in float and rounds once.
    auto img = Image::create(1, 1, 3, SampleType::float32);
    ASSERT_TRUE(img.ok());
    float* p = img->row_as<float>(0);
    p[0] = 0.2f;
    p[1] = 0.4f;
    p[2] = 0.6f;
    auto g = convert(img->view(), SampleType::uint8, 1);
    ASSERT_TRUE(g.ok());
    const double luma = (0.299 * 0.2 + 0.587 * 0.4 + 0.114 * 0.6) * 255.0;  // 88.995
    EXPECT_EQ(sample_at(g->view(), 0, 0, 0), std::floor(luma + 0.5));
}

TEST(ImageConvert, WorksOnRegionViewsAndKeepsTheTag) {
    Image src = make_pattern(10, 10, 3, SampleType::uint8, 9);
    src.set_color_space(ColorSpace::srgb);
    auto region = src.view().region(3, 4, 5, 2);
    ASSERT_TRUE(region.ok());
    auto f = convert_type(*region, SampleType::float32);
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f->color_space(), ColorSpace::srgb);
    EXPECT_EQ(f->width(), 5);
    EXPECT_FLOAT_EQ(float(sample_at(f->view(), 1, 1, 2)),
                    float(sample_at(src.view(), 4, 5, 2)) / 255.0f);
}

}  // namespace
}  // namespace imgtool
