// Tests of psnr_from_mse and error_stats: hand-worked values, peaks of every sample type,
// identical images, strided views, accuracy on a large image, NaN handling, error rules, and a
// cross-check against ImageMagick's `compare` when it is installed.
#include "color/core/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "color/core/image.hpp"
#include "test_util.hpp"

namespace imgtool {
namespace {

using test::make_pattern;
using test::sample_at;
using test::set_sample;

constexpr double kInf = std::numeric_limits<double>::infinity();

using test::make_image;

// Fills an image from a flat list of samples in row-major, interleaved order.
Image image_from(int w, int h, int ch, SampleType t, const std::vector<double>& samples) {
    Image img = make_image(w, h, ch, t);
    EXPECT_EQ(samples.size(), std::size_t(w) * h * ch);
    std::size_t i = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < ch; ++c) set_sample(img.view(), x, y, c, samples[i++]);
    return img;
}

TEST(MetricsTest, PsnrFromMse) {
    EXPECT_EQ(psnr_from_mse(0.0, 255.0), kInf);
    EXPECT_EQ(psnr_from_mse(0.0, 1.0), kInf);
    EXPECT_DOUBLE_EQ(psnr_from_mse(65025.0, 255.0), 0.0);  // mse = peak²
    EXPECT_DOUBLE_EQ(psnr_from_mse(0.01, 1.0), 20.0);      // 10·log10(100)
    EXPECT_DOUBLE_EQ(psnr_from_mse(65025.0 / 1000, 255.0), 30.0);
    EXPECT_TRUE(std::isnan(psnr_from_mse(std::nan(""), 255.0)));
}

// 2×2 RGB uint8, worked by hand.
//   a = (10,20,30) (40,50,60) / (100,150,200) (255,0,128)
//   b = (12,20,27) (40,54,60) / (100,150,200) (250,0,129)
//   R differences 2,0,0,5 -> squares 4+0+0+25 = 29 -> MSE_R = 29/4 = 7.25
//   G differences 0,4,0,0 -> squares 16        -> MSE_G = 16/4 = 4
//   B differences 3,0,0,1 -> squares 9+1 = 10  -> MSE_B = 10/4 = 2.5
//   overall: 55 / 12 samples = 4.583333…
//   PSNR = 10·log10(255² / MSE): 10·log10(65025·12/55) = 10·log10(14187.27…) = 41.51898917…
//   R: 10·log10(65025/7.25) = 39.52742354…, G: 10·log10(16256.25) = 42.11020370…,
//   B: 10·log10(26010) = 44.15140352…; max |a−b| = 5.
TEST(MetricsTest, HandWorked2x2Rgb) {
    Image a = image_from(2, 2, 3, SampleType::uint8,
                         {10, 20, 30, 40, 50, 60, 100, 150, 200, 255, 0, 128});
    Image b = image_from(2, 2, 3, SampleType::uint8,
                         {12, 20, 27, 40, 54, 60, 100, 150, 200, 250, 0, 129});
    auto r = error_stats(a.view(), b.view());
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_DOUBLE_EQ(r->mse, 55.0 / 12.0);
    EXPECT_NEAR(r->psnr_db, 41.51898917421291, 1e-12);
    EXPECT_EQ(r->max_abs_error, 5.0);
    EXPECT_EQ(r->peak, 255.0);
    ASSERT_EQ(r->channel_mse.size(), 3u);
    ASSERT_EQ(r->channel_psnr_db.size(), 3u);
    EXPECT_DOUBLE_EQ(r->channel_mse[0], 7.25);
    EXPECT_DOUBLE_EQ(r->channel_mse[1], 4.0);
    EXPECT_DOUBLE_EQ(r->channel_mse[2], 2.5);
    EXPECT_NEAR(r->channel_psnr_db[0], 39.52742354296917, 1e-12);
    EXPECT_NEAR(r->channel_psnr_db[1], 42.11020369539948, 1e-12);
    EXPECT_NEAR(r->channel_psnr_db[2], 44.15140352195873, 1e-12);

    // Swapping the arguments changes nothing.
    auto s = error_stats(b.view(), a.view());
    ASSERT_TRUE(s.ok());
    EXPECT_EQ(s->mse, r->mse);
    EXPECT_EQ(s->max_abs_error, r->max_abs_error);
    EXPECT_EQ(s->channel_mse, r->channel_mse);
}

TEST(MetricsTest, IdenticalImagesHaveZeroErrorAndInfinitePsnr) {
    for (SampleType t : {SampleType::uint8, SampleType::uint16, SampleType::float32}) {
        Image a = make_pattern(17, 9, 4, t, 3);
        Image b = a.clone();
        auto r = error_stats(a.view(), b.view());
        ASSERT_TRUE(r.ok());
        EXPECT_EQ(r->mse, 0.0);
        EXPECT_EQ(r->psnr_db, kInf);
        EXPECT_EQ(r->max_abs_error, 0.0);
        EXPECT_EQ(r->peak, sample_peak(t));
        ASSERT_EQ(r->channel_mse.size(), 4u);
        for (int c = 0; c < 4; ++c) {
            EXPECT_EQ(r->channel_mse[c], 0.0);
            EXPECT_EQ(r->channel_psnr_db[c], kInf);
        }
    }
}

// Only one channel differs: the others keep PSNR +inf, the overall MSE is diluted by 1/channels.
TEST(MetricsTest, PerChannelValues) {
    Image a = make_image(4, 1, 2, SampleType::uint8);  // gray-alpha, all zero
    Image b = make_image(4, 1, 2, SampleType::uint8);
    // Alpha differences 1,2,3,4 -> squares 1+4+9+16 = 30 -> MSE_A = 30/4 = 7.5; MSE_Y = 0;
    // overall 30/8 = 3.75; max 4.
    for (int x = 0; x < 4; ++x) set_sample(b.view(), x, 0, 1, x + 1);
    auto r = error_stats(a.view(), b.view());
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->channel_mse[0], 0.0);
    EXPECT_EQ(r->channel_psnr_db[0], kInf);
    EXPECT_DOUBLE_EQ(r->channel_mse[1], 7.5);
    EXPECT_NEAR(r->channel_psnr_db[1], 10 * std::log10(65025.0 / 7.5), 1e-12);
    EXPECT_DOUBLE_EQ(r->mse, 3.75);
    EXPECT_NEAR(r->psnr_db, 10 * std::log10(65025.0 / 3.75), 1e-12);
    EXPECT_EQ(r->max_abs_error, 4.0);
}

// 1×1 gray uint16: 1000 vs 1100 -> MSE = 100² = 10000; PSNR = 10·log10(65535²/10⁴) = 56.3294661…
TEST(MetricsTest, Uint16Peak) {
    Image a = image_from(1, 1, 1, SampleType::uint16, {1000});
    Image b = image_from(1, 1, 1, SampleType::uint16, {1100});
    auto r = error_stats(a.view(), b.view());
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->peak, 65535.0);
    EXPECT_EQ(r->mse, 10000.0);
    EXPECT_NEAR(r->psnr_db, 56.32946607530499, 1e-12);
    EXPECT_EQ(r->max_abs_error, 100.0);
}

// 2×1 gray float: (0.5, 0.25) vs (0.25, 0.25) -> squares 0.0625 + 0 -> MSE = 0.03125 = 1/32;
// PSNR = 10·log10(1/(1/32)) = 10·log10(32) = 15.0514997…; max 0.25. All exact in binary.
TEST(MetricsTest, FloatPeak) {
    Image a = image_from(2, 1, 1, SampleType::float32, {0.5, 0.25});
    Image b = image_from(2, 1, 1, SampleType::float32, {0.25, 0.25});
    auto r = error_stats(a.view(), b.view());
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->peak, 1.0);
    EXPECT_EQ(r->mse, 0.03125);
    EXPECT_NEAR(r->psnr_db, 15.051499783199061, 1e-12);
    EXPECT_EQ(r->max_abs_error, 0.25);
}

// 1×1 RGBA uint8, black transparent vs white opaque: every difference is 255, so MSE = 255² and
// PSNR = 10·log10(1) = 0 exactly. Alpha counts like any other channel.
TEST(MetricsTest, OnePixelImages) {
    Image a = image_from(1, 1, 4, SampleType::uint8, {0, 0, 0, 0});
    Image b = image_from(1, 1, 4, SampleType::uint8, {255, 255, 255, 255});
    auto r = error_stats(a.view(), b.view());
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->mse, 65025.0);
    EXPECT_EQ(r->psnr_db, 0.0);
    EXPECT_EQ(r->max_abs_error, 255.0);
    for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(r->channel_mse[c], 65025.0);
        EXPECT_EQ(r->channel_psnr_db[c], 0.0);
    }

    Image g1 = image_from(1, 1, 1, SampleType::uint8, {7});
    Image g2 = image_from(1, 1, 1, SampleType::uint8, {7});
    auto z = error_stats(g1.view(), g2.view());
    ASSERT_TRUE(z.ok());
    EXPECT_EQ(z->mse, 0.0);
    EXPECT_EQ(z->psnr_db, kInf);
}

// A region view keeps its parent's stride; the result must equal that of a packed copy, and of a
// direct computation with sample_at.
TEST(MetricsTest, StridedViewsMatchPackedCopies) {
    Image a = make_pattern(30, 20, 3, SampleType::uint16, 1);
    Image b = make_pattern(30, 20, 3, SampleType::uint16, 2);
    auto ra = a.view().region(5, 3, 17, 11);
    auto rb = b.view().region(9, 6, 17, 11);
    ASSERT_TRUE(ra.ok() && rb.ok());
    Image pa = std::move(Image::copy_of(*ra).value());
    Image pb = std::move(Image::copy_of(*rb).value());

    auto v = error_stats(*ra, *rb);
    auto p = error_stats(pa.view(), pb.view());
    ASSERT_TRUE(v.ok() && p.ok());
    EXPECT_EQ(v->mse, p->mse);
    EXPECT_EQ(v->channel_mse, p->channel_mse);
    EXPECT_EQ(v->max_abs_error, p->max_abs_error);

    double sum = 0, mx = 0;
    for (int y = 0; y < 11; ++y)
        for (int x = 0; x < 17; ++x)
            for (int c = 0; c < 3; ++c) {
                double d = sample_at(*ra, x, y, c) - sample_at(*rb, x, y, c);
                sum += d * d;
                mx = std::max(mx, std::fabs(d));
            }
    EXPECT_NEAR(v->mse, sum / (17 * 11 * 3), 1e-9 * v->mse);
    EXPECT_EQ(v->max_abs_error, mx);
    EXPECT_GT(v->mse, 0.0);
}

// 5000×4000 = 2·10⁷ samples. Single-precision accumulation would stall above 2^24; the exact
// sum, counted in integers here, must come back to the last bit.
TEST(MetricsTest, AccurateOnLargeImage) {
    const int w = 5000, h = 4000;
    Image a = make_image(w, h, 1, SampleType::uint8);
    Image b = make_image(w, h, 1, SampleType::uint8);
    std::uint64_t exact = 0;
    for (int y = 0; y < h; ++y) {
        auto* pb = b.row_as<std::uint8_t>(y);
        for (int x = 0; x < w; ++x) {
            const std::uint8_t d = static_cast<std::uint8_t>((x * 7 + y * 3) % 5);  // 0..4
            pb[x] = d;
            exact += std::uint64_t(d) * d;
        }
    }
    auto r = error_stats(a.view(), b.view());
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->mse, double(exact) / (double(w) * h));
    EXPECT_EQ(r->channel_mse[0], r->mse);
    EXPECT_EQ(r->max_abs_error, 4.0);
}

// Documented: a NaN makes the MSE and PSNR of its channel and overall NaN, and the max error NaN;
// other channels are unaffected.
TEST(MetricsTest, NanSamplesPropagate) {
    Image a = make_image(3, 2, 3, SampleType::float32);
    Image b = make_image(3, 2, 3, SampleType::float32);
    set_sample(b.view(), 1, 0, 0, 0.5);  // G channel differs by 0.5 at one pixel
    set_sample(b.view(), 1, 0, 1, 0.5);
    set_sample(a.view(), 2, 1, 0, std::numeric_limits<double>::quiet_NaN());
    auto r = error_stats(a.view(), b.view());
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(std::isnan(r->mse));
    EXPECT_TRUE(std::isnan(r->psnr_db));
    EXPECT_TRUE(std::isnan(r->max_abs_error));
    EXPECT_TRUE(std::isnan(r->channel_mse[0]));
    EXPECT_TRUE(std::isnan(r->channel_psnr_db[0]));
    EXPECT_DOUBLE_EQ(r->channel_mse[1], 0.25 / 6);
    EXPECT_EQ(r->channel_mse[2], 0.0);
    EXPECT_EQ(r->channel_psnr_db[2], kInf);
}

TEST(MetricsTest, SizeMismatchErrors) {
    Image base = make_image(4, 4, 3, SampleType::uint8);
    struct Case {
        Image other;
        const char* needle;  // a fragment the message must contain for the other image
    };
    std::vector<Case> cases;
    cases.push_back({make_image(5, 4, 3, SampleType::uint8), "5x4"});
    cases.push_back({make_image(4, 5, 3, SampleType::uint8), "4x5"});
    cases.push_back({make_image(4, 4, 4, SampleType::uint8), "4 channels"});
    cases.push_back({make_image(4, 4, 1, SampleType::uint8), "1 channel"});
    cases.push_back({make_image(4, 4, 3, SampleType::uint16), "uint16"});
    cases.push_back({make_image(4, 4, 3, SampleType::float32), "float"});
    for (const Case& c : cases) {
        for (bool swap : {false, true}) {
            auto r = swap ? error_stats(c.other.view(), base.view())
                          : error_stats(base.view(), c.other.view());
            ASSERT_FALSE(r.ok()) << c.needle;
            EXPECT_EQ(r.error().kind, ErrorKind::size_mismatch);
            const std::string& m = r.error().message;
            EXPECT_NE(m.find(c.needle), std::string::npos) << m;
            EXPECT_NE(m.find("4x4 rgb (3 channels) uint8"), std::string::npos) << m;
        }
    }
}

TEST(MetricsTest, EmptyImagesAreInvalid) {
    Image e = make_image(0, 0, 3, SampleType::uint8);
    Image e2 = make_image(0, 0, 3, SampleType::uint8);
    Image full = make_image(2, 2, 3, SampleType::uint8);
    auto r = error_stats(e.view(), e2.view());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::invalid_argument);

    auto zero_wide = full.view().region(1, 0, 0, 2);
    ASSERT_TRUE(zero_wide.ok());
    auto r2 = error_stats(*zero_wide, *zero_wide);
    ASSERT_FALSE(r2.ok());
    EXPECT_EQ(r2.error().kind, ErrorKind::invalid_argument);

    auto r3 = error_stats(ConstImageView{}, full.view());
    ASSERT_FALSE(r3.ok());
    EXPECT_EQ(r3.error().kind, ErrorKind::invalid_argument);
}

// ---- ImageMagick cross-check -----------------------------------------------------------------

constexpr const char* kCompare = "/usr/bin/compare";

// Runs a command through the shell and returns everything it printed (stdout and stderr).
std::string run(const std::string& cmd) {
    std::string out;
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    if (!p) return out;
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    pclose(p);  // compare exits 1 when the images differ; only the output matters
    return out;
}

bool have_imagemagick_compare() {
    if (!std::filesystem::exists(kCompare)) return false;
    return run(std::string(kCompare) + " -version").find("ImageMagick") != std::string::npos;
}

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// Binary PPM (P6, maxval 255) of a packed uint8 RGB image.
void write_ppm(const std::filesystem::path& path, const Image& img) {
    ASSERT_EQ(img.channels(), 3);
    ASSERT_EQ(img.type(), SampleType::uint8);
    std::ofstream f(path, std::ios::binary);
    f << "P6\n" << img.width() << " " << img.height() << "\n255\n";
    f.write(reinterpret_cast<const char*>(img.data()), std::streamsize(img.size_bytes()));
    ASSERT_TRUE(f.good());
}

TEST(MetricsImageMagick, PsnrAndMseMatchCompare) {
    if (!have_imagemagick_compare()) GTEST_SKIP() << "ImageMagick compare not installed";
    const auto dir = test::scratch_dir();

    struct Pair {
        int w, h;
        std::uint32_t seed_a, seed_b;
    };
    for (Pair pr : {Pair{64, 48, 1, 2}, Pair{13, 7, 5, 9}, Pair{1, 1, 3, 4}}) {
        Image a = make_pattern(pr.w, pr.h, 3, SampleType::uint8, pr.seed_a);
        Image b = make_pattern(pr.w, pr.h, 3, SampleType::uint8, pr.seed_b);
        const auto pa = dir / "a.ppm", pb = dir / "b.ppm";
        write_ppm(pa, a);
        write_ppm(pb, b);
        auto r = error_stats(a.view(), b.view());
        ASSERT_TRUE(r.ok());
        ASSERT_GT(r->mse, 0.0);

        // PSNR, default output precision (6 significant digits).
        const std::string psnr_out = run(std::string(kCompare) + " -metric PSNR " + quoted(pa) +
                                         " " + quoted(pb) + " null:");
        double im_psnr = std::strtod(psnr_out.c_str(), nullptr);
        EXPECT_NEAR(r->psnr_db, im_psnr, 0.01) << "ImageMagick said: " << psnr_out;

        // MSE: IM prints "raw (normalised)", raw in its Q16 quantum (normalised · 65535), the
        // normalised value being MSE / peak². Ask for 12 digits for a tight comparison.
        const std::string mse_out = run(std::string(kCompare) + " -precision 12 -metric MSE " +
                                        quoted(pa) + " " + quoted(pb) + " null:");
        double raw = 0, normalised = 0;
        ASSERT_EQ(std::sscanf(mse_out.c_str(), "%lf (%lf)", &raw, &normalised), 2)
            << "ImageMagick said: " << mse_out;
        EXPECT_NEAR(r->mse, normalised * 255.0 * 255.0, 1e-8 * r->mse) << mse_out;
        EXPECT_NEAR(r->mse, raw / 65535.0 * 255.0 * 255.0, 1e-8 * r->mse) << mse_out;

        std::printf("[ImageMagick] %dx%d: PSNR ours %.6f dB, IM %s; MSE ours %.9f, IM %s", pr.w,
                    pr.h, r->psnr_db, psnr_out.substr(0, psnr_out.find('\n')).c_str(), r->mse,
                    mse_out.c_str());
        if (mse_out.empty() || mse_out.back() != '\n') std::printf("\n");
    }
}

TEST(MetricsImageMagick, IdenticalImagesAreInfiniteForBoth) {
    if (!have_imagemagick_compare()) GTEST_SKIP() << "ImageMagick compare not installed";
    const auto dir = test::scratch_dir();
    Image a = make_pattern(20, 10, 3, SampleType::uint8, 7);
    write_ppm(dir / "a.ppm", a);
    const std::string out = run(std::string(kCompare) + " -metric PSNR " + quoted(dir / "a.ppm") +
                                " " + quoted(dir / "a.ppm") + " null:");
    EXPECT_EQ(out.substr(0, 3), "inf") << out;
    auto r = error_stats(a.view(), a.view());
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->psnr_db, kInf);
}

}  // namespace
}  // namespace imgtool
