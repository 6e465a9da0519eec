// CIE L*a*b*, LCh and the colour differences ΔE*76, ΔE*94, CIEDE2000.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "color/delta_e.hpp"
#include "color/core/image_convert.hpp"
#include "color/lab.hpp"
#include "test_util.hpp"

namespace imgtool::color {
namespace {

struct SharmaPair {
    Vec3 lab1, lab2;
    double de00;
};

std::vector<SharmaPair> load_sharma() {
    std::ifstream in(test::repo_path("tests/color/data/ciede2000_sharma2005.csv"));
    std::vector<SharmaPair> pairs;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream row(line);
        SharmaPair p;
        row >> p.lab1[0] >> p.lab1[1] >> p.lab1[2] >> p.lab2[0] >> p.lab2[1] >> p.lab2[2] >> p.de00;
        pairs.push_back(p);
    }
    return pairs;
}

TEST(DeltaE, Ciede2000MatchesAll34SharmaPairs) {
    const auto pairs = load_sharma();
    ASSERT_EQ(pairs.size(), 34u);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const SharmaPair& p = pairs[i];
        // The table is printed to 4 decimals: agreement to 1e-4 is what it can show.
        EXPECT_NEAR(delta_e2000(p.lab1, p.lab2), p.de00, 1e-4) << "pair " << i + 1;
        EXPECT_NEAR(delta_e2000(p.lab2, p.lab1), p.de00, 1e-4) << "pair " << i + 1 << " swapped";
    }
}

TEST(DeltaE, BasicProperties) {
    const Vec3 a{50, 20, -30}, b{60, -10, 15};
    EXPECT_EQ(delta_e2000(a, a), 0);
    EXPECT_EQ(delta_e94(a, a), 0);
    EXPECT_DOUBLE_EQ(delta_e76(a, b), std::sqrt(100.0 + 900 + 2025));
    EXPECT_NEAR(delta_e2000(a, b), delta_e2000(b, a), 1e-12);
    // Lightness-only difference around L̄ = 50: S_L = 1, so ΔE00 = ΔE94 = ΔE76 = ΔL; at
    // L̄ = 51, S_L = 1 + 0.015 / √21.
    EXPECT_NEAR(delta_e2000({49, 0, 0}, {51, 0, 0}), 2, 1e-12);
    EXPECT_NEAR(delta_e2000({50, 0, 0}, {52, 0, 0}), 2 / (1 + 0.015 / std::sqrt(21.0)), 1e-12);
    EXPECT_NEAR(delta_e94({50, 0, 0}, {52, 0, 0}), 2, 1e-12);
    // ΔE94 reference (CIE 116 example computed by hand): chroma difference 10 at C1 = 40:
    // ΔC / (1 + 0.045·40) = 10 / 2.8.
    EXPECT_NEAR(delta_e94({50, 40, 0}, {50, 30, 0}), 10 / 2.8, 1e-12);
    EXPECT_NEAR(delta_e2000({100, 0, 0}, {0, 0, 0}), 100, 1e-9);
}

TEST(Lab, StressWhiteAndBlack) {
    const Vec3 white = xyz_to_lab(xy_to_xyz(kWhiteD65));
    EXPECT_NEAR(white[0], 100, 1e-12);
    EXPECT_NEAR(white[1], 0, 1e-12);
    EXPECT_NEAR(white[2], 0, 1e-12);
    const Vec3 black = xyz_to_lab({0, 0, 0});
    EXPECT_NEAR(black[0], 0, 1e-12);
    // sRGB red in Lab (D65): L 53.24, a 80.09, b 67.20 (computed from the derived matrix).
    const Vec3 red = srgb_to_lab({1, 0, 0});
    EXPECT_NEAR(red[0], 53.24, 0.01);
    EXPECT_NEAR(red[1], 80.09, 0.01);
    EXPECT_NEAR(red[2], 67.20, 0.01);
    const Vec3 red8 = srgb8_to_lab(255, 0, 0);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(red8[std::size_t(k)], red[std::size_t(k)], 1e-12);
}

TEST(Lab, RoundTripsInDouble) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 10000; ++i) {
        const Vec3 xyz{u(rng), u(rng), u(rng)};
        for (Chromaticity w : {kWhiteD65, kWhiteD50}) {
            const Vec3 back = lab_to_xyz(xyz_to_lab(xyz, w), w);
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[std::size_t(k)], xyz[std::size_t(k)], 1e-12);
        }
        const Vec3 lab = xyz_to_lab(xyz);
        const Vec3 lab2 = lch_to_lab(lab_to_lch(lab));
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(lab2[std::size_t(k)], lab[std::size_t(k)], 1e-12);
    }
}

TEST(Lab, LchHueRange) {
    EXPECT_EQ(lab_to_lch({50, 0, 0})[2], 0);  // achromatic: hue 0 by definition
    EXPECT_NEAR(lab_to_lch({50, 10, -1e-12})[2], 360 - 5.7e-12, 1e-9);
    EXPECT_LT(lab_to_lch({50, 10, -1e-300})[2], 360);
    EXPECT_NEAR(lab_to_lch({50, 0, 10})[2], 90, 1e-12);
    EXPECT_NEAR(lab_to_lch({50, -10, 0})[2], 180, 1e-12);
}

TEST(DeltaE, ImageStats) {
    Image a = test::make_pattern(16, 8, 3, SampleType::uint8, 3);
    Image b = test::make_pattern(16, 8, 3, SampleType::uint8, 3);
    auto same = delta_e2000_stats(a.view(), b.view());
    ASSERT_TRUE(same.ok());
    EXPECT_EQ(same->max, 0);
    EXPECT_EQ(same->pixels, 128u);
    test::set_sample(b.view(), 3, 2, 0, test::sample_at(b.view(), 3, 2, 0) < 128 ? 255 : 0);
    auto one = delta_e2000_stats(a.view(), b.view());
    ASSERT_TRUE(one.ok());
    EXPECT_GT(one->max, 5);
    EXPECT_NEAR(one->mean, one->max / 128, 1e-12);
    EXPECT_EQ(one->p95, 0);  // one pixel in 128 differs: below the 95th percentile
    // The float path (encoded [0, 1]) agrees with the 8-bit table path.
    auto fa = convert_type(a.view(), SampleType::float32);
    auto fb = convert_type(b.view(), SampleType::float32);
    auto f = delta_e2000_stats(fa->view(), fb->view());
    ASSERT_TRUE(f.ok());
    EXPECT_NEAR(f->max, one->max, 1e-4);
    EXPECT_NEAR(f->mean, one->mean, 1e-6);
    Image grey = test::make_pattern(16, 8, 1, SampleType::uint8, 3);
    Image grey2 = test::make_pattern(16, 8, 1, SampleType::uint8, 3);
    EXPECT_FALSE(delta_e2000_stats(grey.view(), grey2.view()).ok());
}

}  // namespace
}  // namespace imgtool::color
