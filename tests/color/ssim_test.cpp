// Tests of ssim: exact values on identical and constant images, symmetry, agreement with a plain
// 2-D reference written here (full and truncated windows), invariance to the sample type's
// scale, luma and alpha handling, monotonic response to noise, and the error rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "color/core/image.hpp"
#include "color/core/metrics.hpp"
#include "test_util.hpp"

namespace imgtool {
namespace {

using test::make_pattern;
using test::sample_at;
using test::set_sample;

using test::make_image;

Image constant_image(int w, int h, int ch, SampleType t, const std::vector<double>& pixel) {
    Image img = make_image(w, h, ch, t);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < ch; ++c) set_sample(img.view(), x, y, c, pixel[c]);
    return img;
}

double ssim_of(ConstImageView a, ConstImageView b) {
    auto r = ssim(a, b);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? *r : std::nan("");
}

// The reference: Wang et al. 2004 / ssim_index.m written out directly. A 2-D Gaussian window
// exp(-(dx² + dy²) / (2·1.5²)) over an nx × ny block (nx = min(11, width), centred), normalised
// so its weights sum to 1; for every position where the block fits, weighted sums of a, b, a²,
// b², ab give μ, σ², σab; the SSIM map is averaged.
double reference_ssim(ConstImageView a, ConstImageView b) {
    const int w = a.width(), h = a.height(), ch = a.channels();
    auto luma = [&](ConstImageView v, int x, int y) {
        if (ch >= 3) {
            return 0.299 * sample_at(v, x, y, 0) + 0.587 * sample_at(v, x, y, 1) +
                   0.114 * sample_at(v, x, y, 2);
        }
        return sample_at(v, x, y, 0);
    };
    const int nx = std::min(11, w), ny = std::min(11, h);
    const double cx = (nx - 1) / 2.0, cy = (ny - 1) / 2.0;
    std::vector<double> win(std::size_t(nx) * ny);
    double wsum = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            double d2 = (i - cx) * (i - cx) + (j - cy) * (j - cy);
            win[j * nx + i] = std::exp(-d2 / (2 * 1.5 * 1.5));
            wsum += win[j * nx + i];
        }
    for (double& v : win) v /= wsum;

    const double L = sample_peak(a.type());
    const double C1 = (0.01 * L) * (0.01 * L), C2 = (0.03 * L) * (0.03 * L);
    double total = 0;
    int count = 0;
    for (int oy = 0; oy + ny <= h; ++oy) {
        for (int ox = 0; ox + nx <= w; ++ox) {
            double mu_a = 0, mu_b = 0, aa = 0, bb = 0, ab = 0;
            for (int j = 0; j < ny; ++j) {
                for (int i = 0; i < nx; ++i) {
                    const double wt = win[j * nx + i];
                    const double va = luma(a, ox + i, oy + j);
                    const double vb = luma(b, ox + i, oy + j);
                    mu_a += wt * va;
                    mu_b += wt * vb;
                    aa += wt * va * va;
                    bb += wt * vb * vb;
                    ab += wt * va * vb;
                }
            }
            const double var_a = aa - mu_a * mu_a;
            const double var_b = bb - mu_b * mu_b;
            const double cov = ab - mu_a * mu_b;
            total += ((2 * mu_a * mu_b + C1) * (2 * cov + C2)) /
                     ((mu_a * mu_a + mu_b * mu_b + C1) * (var_a + var_b + C2));
            ++count;
        }
    }
    return total / count;
}

TEST(SsimTest, IdenticalImagesGiveOne) {
    for (SampleType t : {SampleType::uint8, SampleType::uint16, SampleType::float32}) {
        for (int ch : {1, 2, 3, 4}) {
            Image a = make_pattern(40, 30, ch, t, 11);
            Image b = a.clone();
            EXPECT_NEAR(ssim_of(a.view(), b.view()), 1.0, 1e-12) << to_string(t) << " " << ch;
        }
    }
    Image small = make_pattern(7, 5, 3, SampleType::uint8, 2);
    EXPECT_NEAR(ssim_of(small.view(), small.view()), 1.0, 1e-12);
}

// Constant images: σ = 0 everywhere, so the structure term is C2/C2 = 1 and every map value is
// the luminance term (2ab + C1) / (a² + b² + C1).
TEST(SsimTest, ConstantImagesGiveLuminanceTerm) {
    {
        // uint8: L = 255, C1 = (0.01·255)² = 2.55² = 6.5025. a = 100, b = 150:
        // (2·100·150 + 6.5025) / (100² + 150² + 6.5025) = 30006.5025 / 32506.5025 = 0.923091…
        Image a = constant_image(20, 15, 1, SampleType::uint8, {100});
        Image b = constant_image(20, 15, 1, SampleType::uint8, {150});
        const double c1 = 6.5025;
        const double expected = (2 * 100.0 * 150 + c1) / (100.0 * 100 + 150.0 * 150 + c1);
        EXPECT_NEAR(expected, 0.9230923105, 1e-9);  // the fraction above, by hand
        EXPECT_NEAR(ssim_of(a.view(), b.view()), expected, 1e-12);
    }
    {
        // uint16: L = 65535, C1 = (655.35)²; a = 1000, b = 60000.
        Image a = constant_image(12, 12, 1, SampleType::uint16, {1000});
        Image b = constant_image(12, 12, 1, SampleType::uint16, {60000});
        const double c1 = 655.35 * 655.35;
        const double expected = (2 * 1000.0 * 60000 + c1) / (1000.0 * 1000 + 60000.0 * 60000 + c1);
        EXPECT_NEAR(ssim_of(a.view(), b.view()), expected, 1e-12);
    }
    {
        // float: L = 1, C1 = 10⁻⁴; a = 0.25, b = 0.75 (exact in float):
        // (0.375 + 0.0001) / (0.0625 + 0.5625 + 0.0001) = 0.3751 / 0.6251.
        Image a = constant_image(16, 16, 1, SampleType::float32, {0.25});
        Image b = constant_image(16, 16, 1, SampleType::float32, {0.75});
        EXPECT_NEAR(ssim_of(a.view(), b.view()), 0.3751 / 0.6251, 1e-12);
    }
    {
        // RGB, luma of the stored values: Y'(10, 200, 30) = 2.99 + 117.4 + 3.42 = 123.81;
        // Y'(50, 50, 50) = 50. Alpha (4th channel) is ignored.
        Image a = constant_image(14, 13, 4, SampleType::uint8, {10, 200, 30, 255});
        Image b = constant_image(14, 13, 4, SampleType::uint8, {50, 50, 50, 0});
        const double c1 = 6.5025;
        const double expected = (2 * 123.81 * 50 + c1) / (123.81 * 123.81 + 50.0 * 50 + c1);
        EXPECT_NEAR(ssim_of(a.view(), b.view()), expected, 1e-12);
    }
    {
        // 1×1: a 1-tap window; 0 vs 255 gives C1 / (255² + C1).
        Image a = constant_image(1, 1, 1, SampleType::uint8, {0});
        Image b = constant_image(1, 1, 1, SampleType::uint8, {255});
        EXPECT_NEAR(ssim_of(a.view(), b.view()), 6.5025 / (65025 + 6.5025), 1e-15);
        EXPECT_NEAR(ssim_of(a.view(), a.view()), 1.0, 1e-15);
    }
}

TEST(SsimTest, SymmetricInItsArguments) {
    for (SampleType t : {SampleType::uint8, SampleType::float32}) {
        Image a = make_pattern(40, 30, 3, t, 1);
        Image b = make_pattern(40, 30, 3, t, 2);
        const double ab = ssim_of(a.view(), b.view());
        const double ba = ssim_of(b.view(), a.view());
        EXPECT_DOUBLE_EQ(ab, ba);
        EXPECT_LT(ab, 1.0);
        EXPECT_GT(ab, 0.0);
    }
}

TEST(SsimTest, MatchesPlainReference) {
    struct Case {
        int w, h, ch;
        SampleType t;
    };
    const Case cases[] = {
        {40, 30, 3, SampleType::uint8},  // full 11×11 window, 30×20 map
        {40, 30, 1, SampleType::uint16},
        {40, 30, 4, SampleType::float32},
        {7, 5, 3, SampleType::uint8},  // truncated both ways: 7×5 window, one position
        {7, 5, 2, SampleType::float32},
        {6, 4, 1, SampleType::uint8},    // even sizes: window sampled at half-integer offsets
        {25, 6, 3, SampleType::uint8},   // truncated vertically only: 15×1 map
        {4, 19, 1, SampleType::uint16},  // truncated horizontally only: 1×9 map
        {11, 11, 3, SampleType::uint8},  // exactly one full window
        {12, 13, 1, SampleType::uint8},
    };
    for (const Case& c : cases) {
        Image a = make_pattern(c.w, c.h, c.ch, c.t, 1);
        Image b = make_pattern(c.w, c.h, c.ch, c.t, 2);
        const double got = ssim_of(a.view(), b.view());
        const double want = reference_ssim(a.view(), b.view());
        EXPECT_NEAR(got, want, 1e-9) << c.w << "x" << c.h << "x" << c.ch << " " << to_string(c.t);
        EXPECT_LT(got, 1.0);
    }
}

// A region view keeps its parent's stride: same answer as a packed copy.
TEST(SsimTest, StridedViewsMatchPackedCopies) {
    Image a = make_pattern(50, 40, 3, SampleType::uint8, 1);
    Image b = make_pattern(50, 40, 3, SampleType::uint8, 2);
    auto ra = a.view().region(3, 4, 31, 23);
    auto rb = b.view().region(10, 2, 31, 23);
    ASSERT_TRUE(ra.ok() && rb.ok());
    Image pa = std::move(Image::copy_of(*ra).value());
    Image pb = std::move(Image::copy_of(*rb).value());
    EXPECT_EQ(ssim_of(*ra, *rb), ssim_of(pa.view(), pb.view()));
    EXPECT_NEAR(ssim_of(*ra, *rb), reference_ssim(*ra, *rb), 1e-9);
}

// L follows the sample type, and SSIM is invariant to a common scale (C1, C2 scale with L²):
// the same content as uint8 v, uint16 257·v and float v/255 gives the same SSIM.
TEST(SsimTest, SameContentInEveryTypeGivesSameValue) {
    const int w = 33, h = 21;
    Image a8 = make_pattern(w, h, 3, SampleType::uint8, 4);
    Image b8 = make_pattern(w, h, 3, SampleType::uint8, 5);
    Image a16 = make_image(w, h, 3, SampleType::uint16),
          b16 = make_image(w, h, 3, SampleType::uint16);
    Image af = make_image(w, h, 3, SampleType::float32),
          bf = make_image(w, h, 3, SampleType::float32);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                const double va = sample_at(a8.view(), x, y, c), vb = sample_at(b8.view(), x, y, c);
                set_sample(a16.view(), x, y, c, va * 257);
                set_sample(b16.view(), x, y, c, vb * 257);
                set_sample(af.view(), x, y, c, va / 255);
                set_sample(bf.view(), x, y, c, vb / 255);
            }
    const double s8 = ssim_of(a8.view(), b8.view());
    EXPECT_NEAR(ssim_of(a16.view(), b16.view()), s8, 1e-12);
    EXPECT_NEAR(ssim_of(af.view(), bf.view()), s8, 1e-6);  // float rounding of v/255
}

// Grey R = G = B gives the same luma as the single grey channel; alpha never matters.
TEST(SsimTest, LumaAndAlphaHandling) {
    const int w = 24, h = 18;
    Image ga = make_pattern(w, h, 1, SampleType::uint8, 6);
    Image gb = make_pattern(w, h, 1, SampleType::uint8, 7);
    Image ra = make_image(w, h, 4, SampleType::uint8), rb = make_image(w, h, 4, SampleType::uint8);
    Image la = make_image(w, h, 2, SampleType::uint8), lb = make_image(w, h, 2, SampleType::uint8);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double va = sample_at(ga.view(), x, y, 0), vb = sample_at(gb.view(), x, y, 0);
            for (int c = 0; c < 3; ++c) {
                set_sample(ra.view(), x, y, c, va);
                set_sample(rb.view(), x, y, c, vb);
            }
            set_sample(ra.view(), x, y, 3, (x * 37 + y * 11) % 256);  // unrelated alphas
            set_sample(rb.view(), x, y, 3, (x * 5 + y * 91) % 256);
            set_sample(la.view(), x, y, 0, va);
            set_sample(lb.view(), x, y, 0, vb);
            set_sample(la.view(), x, y, 1, 0);
            set_sample(lb.view(), x, y, 1, 255);
        }
    const double grey = ssim_of(ga.view(), gb.view());
    EXPECT_NEAR(ssim_of(ra.view(), rb.view()), grey, 1e-12);
    EXPECT_EQ(ssim_of(la.view(), lb.view()), grey);

    // A colour change that keeps luma (R up, B down by 0.299/0.114 as much) is invisible.
    Image c1 = constant_image(15, 15, 3, SampleType::float32, {0.5, 0.5, 0.5});
    Image c2 =
        constant_image(15, 15, 3, SampleType::float32, {0.5 + 0.114 * 0.5, 0.5, 0.5 - 0.299 * 0.5});
    EXPECT_NEAR(ssim_of(c1.view(), c2.view()), 1.0, 1e-6);
}

// b = a + t·n with a fixed noise pattern n in [−1, 1]: SSIM falls strictly as t grows.
TEST(SsimTest, NoiseLowersSsimMonotonically) {
    const int w = 64, h = 48;
    Image a = make_pattern(w, h, 1, SampleType::float32, 8);
    Image noise = make_pattern(w, h, 1, SampleType::float32, 9);  // gradient + hash noise
    Image noise2 = make_pattern(w, h, 1, SampleType::float32, 10);
    double previous = ssim_of(a.view(), a.view());
    EXPECT_NEAR(previous, 1.0, 1e-12);
    for (double t : {0.01, 0.02, 0.05, 0.1, 0.2, 0.4, 0.8}) {
        Image b = a.clone();
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                // Difference of two patterns cancels their common gradient: zero-mean-ish noise.
                const double n =
                    (sample_at(noise.view(), x, y, 0) - sample_at(noise2.view(), x, y, 0)) / 0.3;
                set_sample(b.view(), x, y, 0, sample_at(a.view(), x, y, 0) + t * n);
            }
        const double s = ssim_of(a.view(), b.view());
        EXPECT_LT(s, previous) << "t = " << t;
        EXPECT_NEAR(s, reference_ssim(a.view(), b.view()), 1e-9);
        previous = s;
    }
    EXPECT_LT(previous, 0.5);
}

TEST(SsimTest, MismatchErrors) {
    Image base = make_image(16, 16, 3, SampleType::uint8);
    Image others[] = {
        make_image(17, 16, 3, SampleType::uint8),  make_image(16, 15, 3, SampleType::uint8),
        make_image(16, 16, 4, SampleType::uint8),  make_image(16, 16, 1, SampleType::uint8),
        make_image(16, 16, 3, SampleType::uint16), make_image(16, 16, 3, SampleType::float32),
    };
    for (const Image& o : others) {
        for (bool swap : {false, true}) {
            auto r = swap ? ssim(o.view(), base.view()) : ssim(base.view(), o.view());
            ASSERT_FALSE(r.ok());
            EXPECT_EQ(r.error().kind, ErrorKind::size_mismatch);
            EXPECT_NE(r.error().message.find("16x16 rgb (3 channels) uint8"), std::string::npos)
                << r.error().message;
        }
    }
}

TEST(SsimTest, EmptyImagesAreInvalid) {
    Image e = make_image(0, 5, 1, SampleType::uint8);
    auto r = ssim(e.view(), e.view());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::invalid_argument);
    auto r2 = ssim(ConstImageView{}, ConstImageView{});
    ASSERT_FALSE(r2.ok());
    EXPECT_EQ(r2.error().kind, ErrorKind::invalid_argument);
}

}  // namespace
}  // namespace imgtool
