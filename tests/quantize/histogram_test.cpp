// Distinct colours and counts by radix sort, against std::map.
#include <gtest/gtest.h>

#include <map>

#include "quantize/histogram.hpp"
#include "quantize_test_util.hpp"
#include "test_util.hpp"

namespace imgtool::quantize {
namespace {

void expect_matches_map(const Image& img) {
    const ColorHistogram h = build_histogram(img.view());
    std::map<std::uint32_t, std::uint32_t> want;
    for (std::uint32_t k : pixel_keys(img.view())) ++want[k];
    ASSERT_EQ(h.size(), want.size());
    std::size_t i = 0;
    std::uint64_t total = 0;
    for (const auto& [k, n] : want) {
        EXPECT_EQ(h.keys[i], k);
        EXPECT_EQ(h.counts[i], n);
        total += h.counts[i];
        ++i;
    }
    EXPECT_EQ(total, img.view().pixel_count());
    EXPECT_EQ(h.pixels, total);
}

TEST(Histogram, CountsMatchAMapForRgbAndRgba) {
    expect_matches_map(imgtool::test::make_pattern(50, 40, 3, SampleType::uint8, 1));
    expect_matches_map(imgtool::test::make_pattern(50, 40, 4, SampleType::uint8, 2));
    expect_matches_map(test::image_of_colors(30, 30, 3, test::random_colors(17, false)));
    expect_matches_map(test::image_of_colors(30, 30, 4, test::random_colors(9, true)));
}

TEST(Histogram, SingleColourHasOneEntry) {
    const Image img = test::image_of_colors(9, 7, 3, {{10, 20, 30, 255}});
    const ColorHistogram h = build_histogram(img.view());
    ASSERT_EQ(h.size(), 1u);
    EXPECT_EQ(h.keys[0], pack_key({10, 20, 30, 255}));
    EXPECT_EQ(h.counts[0], 63u);
    EXPECT_FALSE(h.has_alpha);
}

}  // namespace
}  // namespace imgtool::quantize
