// Dithering on a horizontal grey ramp mapped to four greys: error diffusion and ordered dither
// keep the local mean (per 16-column band) close to the input's, where plain mapping does not;
// the Bayer matrices are the standard ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "quantize/dither.hpp"
#include "quantize/remap.hpp"
#include "test_util.hpp"

namespace imgtool::quantize {
namespace {

// 256 × 64 grey ramp: value = x.
Image grey_ramp() {
    Image img = imgtool::test::make_image(256, 64, 3, SampleType::uint8);
    for (int y = 0; y < 64; ++y) {
        auto* p = img.row_as<std::uint8_t>(y);
        for (int x = 0; x < 256; ++x)
            for (int c = 0; c < 3; ++c) p[3 * x + c] = std::uint8_t(x);
    }
    return img;
}

Palette four_greys() {
    Palette p;
    for (int v : {0, 85, 170, 255}) p.entries.push_back({std::uint8_t(v), std::uint8_t(v), std::uint8_t(v), 255});
    return p;
}

// Largest |mean(out) − mean(in)| over 16-column bands (all rows, channel R).
double worst_band_error(const Image& in, const IndexedImage& q) {
    double worst = 0;
    for (int band = 0; band < 16; ++band) {
        double a = 0, b = 0;
        for (int y = 0; y < in.height(); ++y) {
            for (int x = band * 16; x < band * 16 + 16; ++x) {
                a += in.row_as<std::uint8_t>(y)[3 * x];
                b += q.palette.entries[q.indices[std::size_t(y) * std::size_t(in.width()) + std::size_t(x)]].r;
            }
        }
        worst = std::max(worst, std::abs(a - b) / (16.0 * in.height()));
    }
    return worst;
}

TEST(Dither, PreservesTheMeanOfAGreyRamp) {
    const Image ramp = grey_ramp();
    const Palette palette = four_greys();
    EXPECT_FLOAT_EQ(palette_spread(palette), 85.0f);
    auto none = remap(ramp.view(), palette, Space::rgb, Dither::none);
    ASSERT_TRUE(none.ok());
    // Without dithering a band at 32..47 all maps to 0 or 85: its mean is off by far more.
    EXPECT_GT(worst_band_error(ramp, *none), 15.0);
    for (Dither d : {Dither::floyd_steinberg, Dither::bayer4, Dither::bayer8}) {
        auto q = remap(ramp.view(), palette, Space::rgb, d);
        ASSERT_TRUE(q.ok());
        EXPECT_LT(worst_band_error(ramp, *q), 4.0) << to_string(d);
        // Overall mean too.
        double a = 0, b = 0;
        for (std::size_t i = 0; i < q->indices.size(); ++i) {
            a += double(i % 256);
            b += q->palette.entries[q->indices[i]].r;
        }
        EXPECT_NEAR(b / double(q->indices.size()), a / double(q->indices.size()), 1.0) << to_string(d);
    }
}

TEST(Dither, BayerMatricesAreTheStandardOnes) {
    EXPECT_EQ(bayer_matrix(2), (std::vector<int>{0, 2, 3, 1}));
    EXPECT_EQ(bayer_matrix(4), (std::vector<int>{0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5}));
    auto m8 = bayer_matrix(8);
    ASSERT_EQ(m8.size(), 64u);
    std::vector<int> sorted = m8;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> want(64);
    std::iota(want.begin(), want.end(), 0);
    EXPECT_EQ(sorted, want);
    EXPECT_EQ(m8[0], 0);
    EXPECT_EQ(m8[1], 32);
}

TEST(Dither, FloydSteinbergMapsFlatColoursInThePaletteExactly) {
    Image flat = imgtool::test::make_image(20, 10, 3, SampleType::uint8);
    for (int y = 0; y < 10; ++y)
        for (int i = 0; i < 60; ++i) flat.row_as<std::uint8_t>(y)[i] = 170;
    auto q = remap(flat.view(), four_greys(), Space::rgb, Dither::floyd_steinberg);
    ASSERT_TRUE(q.ok());
    for (std::uint8_t i : q->indices) EXPECT_EQ(i, 2);
}

TEST(Dither, RemapRefusesBadInputs) {
    const Image grey = imgtool::test::make_image(4, 4, 1, SampleType::uint8);
    EXPECT_FALSE(remap(grey.view(), four_greys(), Space::rgb, Dither::none).ok());
    const Image rgb = imgtool::test::make_image(4, 4, 3, SampleType::uint8);
    EXPECT_FALSE(remap(rgb.view(), Palette{}, Space::rgb, Dither::none).ok());
}

}  // namespace
}  // namespace imgtool::quantize
