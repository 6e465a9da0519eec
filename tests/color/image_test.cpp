// Image allocation, limits, overflow guards, views and regions.
#include <gtest/gtest.h>

#include <cstring>

#include "color/core/checked_math.hpp"
#include "color/core/image.hpp"
#include "test_util.hpp"

namespace imgtool {
namespace {

TEST(Image, CreateHasShapeStrideAndZeroedPixels) {
    auto img = Image::create(7, 3, 3, SampleType::uint16, ColorSpace::srgb);
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img->width(), 7);
    EXPECT_EQ(img->height(), 3);
    EXPECT_EQ(img->channels(), 3);
    EXPECT_EQ(img->pixel_bytes(), 6u);
    EXPECT_EQ(img->stride_bytes(), 42);
    EXPECT_EQ(img->size_bytes(), 126u);
    EXPECT_EQ(img->color_space(), ColorSpace::srgb);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(img->data()) % 64, 0u);
    for (std::byte b : img->bytes()) EXPECT_EQ(b, std::byte{0});
}

TEST(Image, EveryChannelCountAndTypeAndOneByOne) {
    for (int c = 1; c <= 4; ++c) {
        for (SampleType t : {SampleType::uint8, SampleType::uint16, SampleType::float32}) {
            auto img = Image::create(1, 1, c, t);
            ASSERT_TRUE(img.ok());
            EXPECT_EQ(img->size_bytes(), c * sample_bytes(t));
        }
    }
}

TEST(Image, RejectsInvalidChannelCountsAndNegativeSizes) {
    EXPECT_EQ(Image::create(4, 4, 0, SampleType::uint8).error().kind, ErrorKind::invalid_argument);
    EXPECT_EQ(Image::create(4, 4, 5, SampleType::uint8).error().kind, ErrorKind::invalid_argument);
    EXPECT_EQ(Image::create(-1, 4, 3, SampleType::uint8).error().kind,
              ErrorKind::invalid_argument);
}

TEST(Image, PixelLimitIsCheckedBeforeAllocation) {
    ImageLimits small{1000};
    EXPECT_TRUE(Image::create(40, 25, 4, SampleType::float32, ColorSpace::unknown, small).ok());
    auto big = Image::create(40, 26, 1, SampleType::uint8, ColorSpace::unknown, small);
    ASSERT_FALSE(big.ok());
    EXPECT_EQ(big.error().kind, ErrorKind::limit_exceeded);
    EXPECT_NE(big.error().message.find("40x26"), std::string::npos);
    // The default limit (2^28 pixels) refuses a hostile 2^31-1 square without allocating.
    auto huge = Image::create(INT32_MAX, INT32_MAX, 4, SampleType::float32);
    ASSERT_FALSE(huge.ok());
    EXPECT_EQ(huge.error().kind, ErrorKind::limit_exceeded);
}

TEST(Image, ByteSizeOverflowIsDetected) {
    ImageLimits none{UINT64_MAX};
    auto r = checked_image_bytes(std::uint64_t(INT32_MAX), std::uint64_t(INT32_MAX), 4,
                                 SampleType::float32, none);
    // 2^31·2^31·16 = 2^66 bytes overflows 64 bits.
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::limit_exceeded);
    EXPECT_FALSE(checked_image_bytes(std::uint64_t(1) << 40, 1, 1, SampleType::uint8, none).ok());
    EXPECT_EQ(checked_mul(std::size_t(1) << 32, std::size_t(1) << 32), std::nullopt);
    EXPECT_EQ(checked_mul(0, SIZE_MAX), 0u);
    EXPECT_EQ(checked_add(SIZE_MAX, 1), std::nullopt);
    EXPECT_EQ(checked_product({2, 3, 7}), 42u);
}

TEST(Image, ChannelNamesFollowTheConvention) {
    EXPECT_EQ(channel_name(1, 0), "Y");
    EXPECT_EQ(channel_name(2, 1), "A");
    EXPECT_EQ(channel_name(3, 2), "B");
    EXPECT_EQ(channel_name(4, 3), "A");
    EXPECT_FALSE(has_alpha(3));
    EXPECT_TRUE(has_alpha(2));
    EXPECT_EQ(layout_name(4), "rgba");
}

TEST(Image, RegionViewSharesPixelsAndKeepsParentStride) {
    Image img = test::make_pattern(9, 7, 3, SampleType::uint8);
    auto region = img.view().region(2, 3, 4, 2);
    ASSERT_TRUE(region.ok());
    EXPECT_EQ(region->width(), 4);
    EXPECT_EQ(region->height(), 2);
    EXPECT_EQ(region->stride_bytes(), img.stride_bytes());
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x)
            for (int c = 0; c < 3; ++c)
                EXPECT_EQ(test::sample_at(*region, x, y, c),
                          test::sample_at(img.view(), x + 2, y + 3, c));
    // Writing through the view changes the image.
    test::set_sample(*region, 0, 0, 1, 201);
    EXPECT_EQ(test::sample_at(img.view(), 2, 3, 1), 201);
    // A packed copy of the region has the same pixels and its own stride.
    auto copy = Image::copy_of(*region);
    ASSERT_TRUE(copy.ok());
    EXPECT_EQ(copy->stride_bytes(), 12);
    EXPECT_TRUE(same_pixels(copy->view(), *region));
}

TEST(Image, RegionsOutsideTheImageAreErrors) {
    Image img = test::make_pattern(5, 5, 1, SampleType::uint8);
    EXPECT_FALSE(img.view().region(3, 0, 3, 1).ok());
    EXPECT_FALSE(img.view().region(-1, 0, 1, 1).ok());
    EXPECT_FALSE(img.view().region(0, 0, 1, 6).ok());
    EXPECT_TRUE(img.view().region(5, 5, 0, 0).ok());  // empty region at the corner
    EXPECT_TRUE(img.view().region(0, 0, 5, 5).ok());
}

TEST(Image, CloneIsDeepAndSamePixelsComparesContent) {
    Image a = test::make_pattern(6, 4, 4, SampleType::float32);
    Image b = a.clone();
    EXPECT_NE(a.data(), b.data());
    EXPECT_TRUE(same_pixels(a.view(), b.view()));
    test::set_sample(b.view(), 5, 3, 3, 0.123);
    EXPECT_FALSE(same_pixels(a.view(), b.view()));
    Image c = test::make_pattern(6, 4, 3, SampleType::float32);
    EXPECT_FALSE(same_pixels(a.view(), c.view()));
}

}  // namespace
}  // namespace imgtool
