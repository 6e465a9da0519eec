// imgtool's own whole-image conversions (color/image_color.hpp) against OpenColorIO's CPU
// processor (exact mode) with the shipped config, on a dense 33³ grid of every space, for every
// ordered pair of spaces the two share: agreement to 1e-5 (float).
// And CIE L*a*b* against lcms2 (when installed): sRGB built-in profile → Lab D50.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "color/image_color.hpp"
#include "color/lab.hpp"
#include "color/ocio.hpp"
#include "color/rgb_space.hpp"
#include "test_util.hpp"

#ifdef IMGTOOL_HAVE_LCMS2
#include <lcms2.h>
#endif

namespace imgtool::color {
namespace {

constexpr int kGrid = 33;  // 33³ = 35 937 points per space, steps of 1/32

// Every point of the grid {0, 1/32, ..., 1}³ as one 33²×33 float RGB image.
Image grid_image() {
    Image img = test::make_image(kGrid * kGrid, kGrid, 3, SampleType::float32);
    for (int b = 0; b < kGrid; ++b) {
        float* row = img.row_as<float>(b);
        for (int g = 0; g < kGrid; ++g)
            for (int r = 0; r < kGrid; ++r) {
                float* px = row + 3 * (g * kGrid + r);
                px[0] = r / float(kGrid - 1);
                px[1] = g / float(kGrid - 1);
                px[2] = b / float(kGrid - 1);
            }
    }
    return img;
}

std::vector<std::string> shared_spaces(const OcioConfig& cfg) {
    std::vector<std::string> out;
    for (const std::string& n : cfg.color_space_names())
        if (is_image_color_space(n)) out.push_back(n);
    return out;
}

// Two documented exceptions to the plain |ours − OCIO| ≤ 1e-5 comparison:
//  1. Pure-gamma encodings (adobe-rgb) have an infinite slope at 0: a linear value that is 0 in
//     exact arithmetic comes out as ±1e-8 from either implementation and encodes to ±2e-4.
//     Where either encoded result lies below 0.02 (linear < 1.8e-4), the values are compared
//     after decoding (in linear light) instead, to the same 1e-5.
//  2. The sRGB knee. OCIO's ExponentWithLinear (gamma 2.4, offset 0.055) derives its linear
//     segment from gamma and offset so that the curve is C1-continuous: slope 12.9232 below
//     0.0392857. IEC 61966-2-1, which imgtool implements, prints slope 12.92 below 0.04045.
//     Below the knee the two decodes differ by up to 7.6e-7 (linear) and the encodes by up to
//     9.8e-6; after a matrix (gain up to 2) and the other curve (slope 12.92) that adds up to at
//     most 4e-5. So values of a pixel with an sRGB-curve (srgb, p3) source channel below 0.0405,
//     or an sRGB-curve output below 0.0405, are held to kKneeTolerance. The test counts them and
//     requires that they stay a small minority, and that everything else meets 1e-5.
constexpr double kTolerance = 1e-5;
constexpr double kKneeTolerance = 4e-5;
constexpr float kKnee = 0.0405f;

const Transfer& transfer_of(const std::string& space) {
    static const Transfer linear = Transfer::linear();
    const RgbSpace* s = find_rgb_space(space);
    return s ? s->transfer : linear;
}

TEST(OcioAgreement, EverySharedPairOnA33CubedGrid) {
    auto cfg = OcioConfig::load(test::repo_path("data/ocio/config.ocio").string());
    ASSERT_TRUE(cfg.ok()) << cfg.error().describe();
    const auto spaces = shared_spaces(*cfg);
    ASSERT_EQ(spaces.size(), 9u);  // 8 RGB spaces + xyz
    const Image grid = grid_image();
    int pairs = 0;
    double worst_overall = 0, worst_knee_overall = 0;
    for (const std::string& from : spaces) {
        for (const std::string& to : spaces) {
            if (from == to) continue;
            SCOPED_TRACE(from + " -> " + to);
            auto ours = convert_image(grid.view(), from, to);
            ASSERT_TRUE(ours.ok()) << ours.error().describe();
            Image theirs = grid.clone();
            auto proc = cfg->processor(from, to);
            ASSERT_TRUE(proc.ok()) << proc.error().describe();
            ASSERT_TRUE(proc->apply(theirs.view()).ok());
            const float* a = ours->row_as<float>(0);
            const float* b = theirs.row_as<float>(0);
            const float* in = grid.row_as<float>(0);
            const Transfer& tf = transfer_of(to);
            const bool srgb_in = transfer_of(from).kind == TransferKind::srgb;
            const bool srgb_out = tf.kind == TransferKind::srgb;
            double worst = 0, worst_knee = 0;
            std::size_t worst_at = 0, knee = 0;
            const std::size_t n = std::size_t(kGrid) * kGrid * kGrid * 3;
            for (std::size_t i = 0; i < n; ++i) {
                double d = std::fabs(double(a[i]) - double(b[i]));
                if (tf.kind == TransferKind::gamma &&
                    (std::fabs(a[i]) < 0.02f || std::fabs(b[i]) < 0.02f)) {
                    d = std::fabs(decode(tf, a[i]) - decode(tf, b[i]));
                }
                const float* px = in + i / 3 * 3;
                const bool in_knee =
                    (srgb_in && (std::fabs(px[0]) < kKnee || std::fabs(px[1]) < kKnee ||
                                 std::fabs(px[2]) < kKnee)) ||
                    (srgb_out && (std::fabs(a[i]) < kKnee || std::fabs(b[i]) < kKnee));
                if (std::isnan(d)) d = INFINITY;
                if (in_knee) {
                    ++knee;
                    worst_knee = std::fmax(worst_knee, d);
                } else if (d > worst) {
                    worst = d;
                    worst_at = i;
                }
            }
            EXPECT_LE(worst, kTolerance) << "at grid value " << in[worst_at] << " (index "
                                         << worst_at << "): ours " << a[worst_at] << ", OCIO "
                                         << b[worst_at];
            EXPECT_LE(worst_knee, kKneeTolerance);
            EXPECT_LT(knee, n / 3) << "the sRGB-knee exception must stay a minority";
            worst_knee_overall = std::fmax(worst_knee_overall, worst_knee);
            worst_overall = std::fmax(worst_overall, worst);
            ++pairs;
        }
    }
    EXPECT_EQ(pairs, 72);
    std::printf("[ OCIO ] %d ordered pairs, max |ours - OCIO| = %.3g (%.3g at the sRGB knee)\n",
                pairs, worst_overall, worst_knee_overall);
}

// The project's conversion really is compared: a deliberately wrong matrix (P3 taken for sRGB)
// is far outside the tolerance.
TEST(OcioAgreement, TheComparisonCanFail) {
    auto cfg = OcioConfig::load(test::repo_path("data/ocio/config.ocio").string());
    ASSERT_TRUE(cfg.ok());
    const Image grid = grid_image();
    auto ours = convert_image(grid.view(), "p3", "xyz");
    Image theirs = grid.clone();
    ASSERT_TRUE(cfg->processor("srgb", "xyz")->apply(theirs.view()).ok());
    double worst = 0;
    for (std::size_t i = 0; i < std::size_t(kGrid) * kGrid * kGrid * 3; ++i)
        worst = std::fmax(worst, std::fabs(ours->row_as<float>(0)[i] - theirs.row_as<float>(0)[i]));
    EXPECT_GT(worst, 1e-2);
}

// ---- CIE L*a*b* against lcms2 ----------------------------------------------------------------

// lcms2's built-in sRGB profile (Rec.709 primaries, D65 = (0.3127, 0.3290), the IEC curve as ICC
// parametric curve type 4) adapted to the D50 PCS with Bradford, and its D50 Lab profile, whose
// white is ICC's D50 XYZ (0.9642, 1, 0.8249). The same on imgtool's side:
//   Lab = xyz_to_lab(bradford(D65 → D50_icc) · M_srgb · decode(rgb), D50_icc).
// Tolerance 1e-4 in L*, a*, b* (ΔE76 below 2e-4, far below a visible 1): lcms2 evaluates its
// float pipeline (parametric curve, matrix, Lab) in single precision, where L* near 100 has an
// ulp of 7.6e-6 and a* = 500 (f(X) − f(Y)) cancels; measured here: 2e-5.
// With imgtool's own D50 (from xy 0.3457, 0.3585: X = 0.96430, Z = 0.82510) the difference is
// larger (printed, not asserted: it is the two conventions' difference, not an error).
TEST(LabVsLcms2, SrgbToLabD50OnA33CubedGrid) {
#ifndef IMGTOOL_HAVE_LCMS2
    GTEST_SKIP() << "lcms2 is not installed (liblcms2-dev); Lab is not compared with it";
#else
    cmsHPROFILE srgb = cmsCreate_sRGBProfile();
    cmsHPROFILE lab = cmsCreateLab4Profile(nullptr);  // D50
    cmsHTRANSFORM xf = cmsCreateTransform(srgb, TYPE_RGB_DBL, lab, TYPE_Lab_DBL,
                                          INTENT_RELATIVE_COLORIMETRIC,
                                          cmsFLAGS_NOOPTIMIZE | cmsFLAGS_NOCACHE);
    ASSERT_NE(xf, nullptr);
    const cmsCIEXYZ* d50 = cmsD50_XYZ();
    const Chromaticity d50_icc = xyz_to_xy({d50->X, d50->Y, d50->Z});
    const Mat3 adapt_icc = bradford(kWhiteD65, d50_icc) * rgb_space(ColorSpace::srgb).to_xyz;
    const Mat3 adapt_own = bradford(kWhiteD65, kWhiteD50) * rgb_space(ColorSpace::srgb).to_xyz;
    double worst = 0, worst_own = 0;
    for (int r = 0; r < kGrid; ++r)
        for (int g = 0; g < kGrid; ++g)
            for (int b = 0; b < kGrid; ++b) {
                const double in[3] = {r / 32.0, g / 32.0, b / 32.0};
                cmsCIELab out;
                cmsDoTransform(xf, in, &out, 1);
                const Vec3 lin{srgb_decode(in[0]), srgb_decode(in[1]), srgb_decode(in[2])};
                const Vec3 ours = xyz_to_lab(adapt_icc * lin, d50_icc);
                const Vec3 own = xyz_to_lab(adapt_own * lin, kWhiteD50);
                const double ref[3] = {out.L, out.a, out.b};
                for (int c = 0; c < 3; ++c) {
                    worst = std::fmax(worst, std::fabs(ours[std::size_t(c)] - ref[c]));
                    worst_own = std::fmax(worst_own, std::fabs(own[std::size_t(c)] - ref[c]));
                }
            }
    cmsDeleteTransform(xf);
    cmsCloseProfile(lab);
    cmsCloseProfile(srgb);
    EXPECT_LE(worst, 1e-4);
    std::printf("[ lcms2 ] max |Lab ours - lcms2| = %.3g (ICC D50 white); %.3g with D50 from xy\n",
                worst, worst_own);
#endif
}

}  // namespace
}  // namespace imgtool::color
