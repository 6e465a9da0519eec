// Whole-image conversions (color/image_color.hpp) against the scalar double-precision functions
// of rgb_space.hpp / transfer.hpp / lab.hpp, alpha, errors, NaN/Inf, and determinism over thread
// counts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "color/image_color.hpp"
#include "color/lab.hpp"
#include "color/rgb_space.hpp"
#include "color/core/sample_type.hpp"
#include "test_util.hpp"

namespace imgtool::color {
namespace {

using ::testing::HasSubstr;

// The scalar double reference of convert_image for RGB spaces and xyz.
Vec3 reference(const std::string& from, const std::string& to, Vec3 v) {
    auto to_xyz_d65 = [](const RgbSpace& s) {
        const Chromaticity w = s.primaries.white;
        const bool d65 = std::fabs(w.x - kWhiteD65.x) < 1e-9 && std::fabs(w.y - kWhiteD65.y) < 1e-9;
        return d65 ? s.to_xyz : bradford(w, kWhiteD65) * s.to_xyz;
    };
    const RgbSpace* f = find_rgb_space(from);
    const RgbSpace* t = find_rgb_space(to);
    if (f) v = {decode(f->transfer, v[0]), decode(f->transfer, v[1]), decode(f->transfer, v[2])};
    if (from == "lab") v = lab_to_xyz(v);
    if (f && t) v = rgb_to_rgb_matrix(*f, *t) * v;
    else if (f) v = to_xyz_d65(*f) * v;
    else if (t) v = inverse(to_xyz_d65(*t)) * v;
    if (t) v = {encode(t->transfer, v[0]), encode(t->transfer, v[1]), encode(t->transfer, v[2])};
    if (to == "lab") v = xyz_to_lab(v);
    return v;
}

// |ours − reference| within tol; for pure-gamma targets near 0 (infinite slope there) the
// linear values are compared instead (see ocio_test.cpp).
void expect_close(const std::string& to, float ours, double ref, double tol, const std::string& what) {
    const RgbSpace* t = find_rgb_space(to);
    if (t && t->transfer.kind == TransferKind::gamma && std::fabs(ref) < 0.05) {
        EXPECT_NEAR(decode(t->transfer, double(ours)), decode(t->transfer, ref), tol) << what;
    } else {
        EXPECT_NEAR(double(ours), ref, tol * std::fmax(1.0, std::fabs(ref))) << what;
    }
}

Image random_float_image(int w, int h, int channels, float lo, float hi, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> d(lo, hi);
    Image img = test::make_image(w, h, channels, SampleType::float32);
    for (int y = 0; y < h; ++y)
        for (int i = 0; i < w * channels; ++i) img.row_as<float>(y)[i] = d(rng);
    return img;
}

TEST(ImageColor, Srgb8ToLinearXyzLabMatchTheDoubleFunctions) {
    // Every 8-bit code in every channel position.
    Image img = test::make_image(256, 3, 3, SampleType::uint8);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 256; ++x)
            for (int c = 0; c < 3; ++c) img.row_as<std::uint8_t>(y)[3 * x + c] = std::uint8_t((x + 85 * (c + y)) % 256);
    auto lin = convert_image(img.view(), "srgb8", "linear-srgb");
    auto xyz = convert_image(img.view(), "srgb8", "xyz");
    auto lab = convert_image(img.view(), "srgb8", "lab");
    ASSERT_TRUE(lin.ok() && xyz.ok() && lab.ok());
    EXPECT_EQ(lin->color_space(), ColorSpace::linear_srgb);
    EXPECT_EQ(xyz->color_space(), ColorSpace::xyz);
    const double* table = srgb8_to_linear_table_f64();
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 256; ++x) {
            const std::uint8_t* p = img.row_as<std::uint8_t>(y) + 3 * x;
            const Vec3 l{table[p[0]], table[p[1]], table[p[2]]};
            const Vec3 X = rgb_space(ColorSpace::srgb).to_xyz * l;
            const Vec3 L = srgb8_to_lab(p[0], p[1], p[2]);
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(lin->row_as<float>(y)[3 * x + c], l[std::size_t(c)], 1e-6);
                EXPECT_NEAR(xyz->row_as<float>(y)[3 * x + c], X[std::size_t(c)], 1e-6);
                // Lab spans ±100 where a float ulp is 7.6e-6: 1e-4 absolute is 1e-6 relative.
                EXPECT_NEAR(lab->row_as<float>(y)[3 * x + c], L[std::size_t(c)], 1e-4);
            }
        }
}

TEST(ImageColor, EveryRgbPairAndXyzMatchTheDoubleFunctions) {
    // Values below 0 and above 1 on purpose: the odd extension must agree too.
    const Image src = random_float_image(200, 2, 3, -0.2f, 1.2f, 7);
    std::vector<std::string> names;
    for (const RgbSpace& s : rgb_spaces()) names.emplace_back(s.name);
    names.emplace_back("xyz");
    for (const std::string& from : names)
        for (const std::string& to : names) {
            auto out = convert_image(src.view(), from, to);
            ASSERT_TRUE(out.ok()) << out.error().describe();
            for (int y = 0; y < 2; ++y)
                for (int x = 0; x < 200; ++x) {
                    const float* s = src.row_as<float>(y) + 3 * x;
                    const Vec3 ref = reference(from, to, {s[0], s[1], s[2]});
                    for (int c = 0; c < 3; ++c)
                        expect_close(to, out->row_as<float>(y)[3 * x + c], ref[std::size_t(c)], 1e-6,
                                     from + " -> " + to);
                }
        }
}

TEST(ImageColor, LabBothWaysMatchesTheDoubleFunctions) {
    const Image xyz = random_float_image(300, 1, 3, 0.0f, 1.1f, 3);
    auto lab = convert_image(xyz.view(), "xyz", "lab");
    ASSERT_TRUE(lab.ok());
    for (int x = 0; x < 300; ++x) {
        const float* s = xyz.row_as<float>(0) + 3 * x;
        const Vec3 ref = xyz_to_lab({s[0], s[1], s[2]});
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(lab->row_as<float>(0)[3 * x + c], ref[std::size_t(c)], 1e-4);
    }
    auto srgb = convert_image(lab->view(), "lab", "srgb");
    ASSERT_TRUE(srgb.ok());
    for (int x = 0; x < 300; ++x) {
        const float* l = lab->row_as<float>(0) + 3 * x;
        const Vec3 ref = lab_to_srgb({l[0], l[1], l[2]});
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(srgb->row_as<float>(0)[3 * x + c], ref[std::size_t(c)], 1e-6 * std::fmax(1, std::fabs(ref[std::size_t(c)])));
    }
}

TEST(ImageColor, Srgb8OutputRoundsLikeTheSampleRules) {
    const Image src = random_float_image(500, 1, 3, 0.0f, 1.0f, 11);
    auto out = convert_image(src.view(), "linear-srgb", "srgb8");
    ASSERT_TRUE(out.ok());
    EXPECT_EQ(out->type(), SampleType::uint8);
    int off_by_one = 0;
    for (int i = 0; i < 1500; ++i) {
        const int ref = float_to_u8(float(srgb_encode(double(src.row_as<float>(0)[i]))));
        const int got = out->row_as<std::uint8_t>(0)[i];
        EXPECT_LE(std::abs(got - ref), 1);
        off_by_one += got != ref;
    }
    EXPECT_LE(off_by_one, 3);  // only values within float error of a rounding boundary
    // And back: srgb8 → srgb8 is the identity.
    auto again = convert_image(out->view(), "srgb8", "srgb8");
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(std::memcmp(again->data(), out->data(), out->size_bytes()), 0);
}

TEST(ImageColor, AlphaPassesThroughAndNanInfFollowTheCurves) {
    Image img = test::make_image(4, 1, 4, SampleType::float32);
    float* p = img.row_as<float>(0);
    const float v[16] = {0.5f, NAN, 0.2f, 0.25f, INFINITY, 0.1f, -0.5f, 1.0f,
                         0.0f, 1.0f, 0.3f, 0.0f, -INFINITY, 0.4f, 0.6f, 0.75f};
    std::memcpy(p, v, sizeof v);
    auto out = convert_image(img.view(), "linear-srgb", "srgb");
    ASSERT_TRUE(out.ok());
    const float* o = out->row_as<float>(0);
    for (int x = 0; x < 4; ++x) EXPECT_EQ(o[4 * x + 3], v[4 * x + 3]);
    EXPECT_TRUE(std::isnan(o[1]));
    EXPECT_EQ(o[4], INFINITY);
    EXPECT_EQ(o[12], -INFINITY);
    EXPECT_NEAR(o[6], -srgb_encode(0.5), 1e-6);  // odd extension
    auto lab = convert_image(img.view(), "xyz", "lab");
    ASSERT_TRUE(lab.ok());
    EXPECT_TRUE(std::isnan(lab->row_as<float>(0)[0]));  // a NaN in Y makes L NaN

    Image u8 = test::make_image(2, 1, 4, SampleType::uint8);
    u8.row_as<std::uint8_t>(0)[3] = 17;
    u8.row_as<std::uint8_t>(0)[7] = 255;
    auto u8out = convert_image(u8.view(), "srgb8", "xyz");
    ASSERT_TRUE(u8out.ok());
    EXPECT_EQ(u8out->row_as<float>(0)[3], 17 / 255.0f);
    EXPECT_EQ(u8out->row_as<float>(0)[7], 1.0f);
}

TEST(ImageColor, TypedErrors) {
    Image rgbf = test::make_image(2, 2, 3, SampleType::float32);
    auto unknown = convert_image(rgbf.view(), "srgb", "prophoto");
    ASSERT_FALSE(unknown.ok());
    EXPECT_EQ(unknown.error().kind, ErrorKind::invalid_argument);
    EXPECT_THAT(unknown.error().message, HasSubstr("'prophoto'"));
    EXPECT_THAT(unknown.error().message, HasSubstr("rec2020"));
    EXPECT_EQ(convert_image(rgbf.view(), "srgb8", "xyz").error().kind, ErrorKind::invalid_argument);
    Image grey = test::make_image(2, 2, 1, SampleType::float32);
    EXPECT_EQ(convert_image(grey.view(), "srgb", "xyz").error().kind, ErrorKind::invalid_argument);
}

TEST(ImageColor, SameBytesForAnyThreadCount) {
    // 512 × 300 = 153 600 pixels: above the threading threshold.
    const Image u8 = test::make_pattern(512, 300, 4, SampleType::uint8, 5);
    const Image f = random_float_image(512, 300, 3, -0.1f, 1.1f, 9);
    for (auto [src, from, to] : {std::tuple{&u8, "srgb8", "lab"}, std::tuple{&f, "p3", "rec2020"},
                                 std::tuple{&f, "acescg", "srgb8"}}) {
        auto one = convert_image(src->view(), from, to, {1});
        ASSERT_TRUE(one.ok());
        for (int threads : {0, 2, 3, 7}) {
            auto many = convert_image(src->view(), from, to, {threads});
            ASSERT_TRUE(many.ok());
            ASSERT_EQ(many->size_bytes(), one->size_bytes());
            EXPECT_EQ(std::memcmp(many->data(), one->data(), one->size_bytes()), 0)
                << from << " -> " << to << " with " << threads << " threads";
        }
    }
}

}  // namespace
}  // namespace imgtool::color
