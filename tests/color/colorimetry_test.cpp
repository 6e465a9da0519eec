// RGB space matrices derived from primaries, chromatic adaptation and the spectral locus.
#include <gtest/gtest.h>

#include "color/chromaticity.hpp"
#include "color/rgb_space.hpp"
#include "color/spectral.hpp"

namespace imgtool::color {
namespace {

void expect_matrix_near(const Mat3& got, const Mat3& want, double tol, const char* what) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            EXPECT_NEAR(got[i][j], want[i][j], tol) << what << " entry (" << i << "," << j << ")";
}

TEST(RgbSpace, SrgbMatrixMatchesIec61966) {
    // IEC 61966-2-1:1999, 5.2, RGB -> XYZ, as printed (4 decimals).
    const Mat3 published{{{{0.4124, 0.3576, 0.1805},
                           {0.2126, 0.7152, 0.0722},
                           {0.0193, 0.1192, 0.9505}}}};
    expect_matrix_near(rgb_space(ColorSpace::srgb).to_xyz, published, 1e-4, "sRGB to XYZ");
    // The standard's inverse (3.2406, -1.5372, ...) was computed from the rounded forward
    // matrix: inverting the printed matrix reproduces it to 1e-4, while the exact inverse of
    // the derived matrix differs from it by up to 4e-4.
    const Mat3 printed_inverse{{{{3.2406, -1.5372, -0.4986},
                                 {-0.9689, 1.8758, 0.0415},
                                 {0.0557, -0.2040, 1.0570}}}};
    expect_matrix_near(inverse(published), printed_inverse, 1e-4, "inverse of printed");
    const double d = max_abs_difference(rgb_space(ColorSpace::srgb).from_xyz, printed_inverse);
    EXPECT_GT(d, 1e-4);
    EXPECT_LT(d, 5e-4);
}

TEST(RgbSpace, OtherPublishedMatrices) {
    // ITU-R BT.2087-0, Rec.2020 RGB -> XYZ.
    expect_matrix_near(rgb_space(ColorSpace::rec2020).to_xyz,
                       {{{{0.6370, 0.1446, 0.1689}, {0.2627, 0.6780, 0.0593},
                          {0.0000, 0.0281, 1.0610}}}},
                       1e-4, "Rec.2020");
    // Academy S-2014-004, AP1 -> XYZ (10 decimals; same chromaticities, so to 1e-9).
    expect_matrix_near(rgb_space(ColorSpace::acescg).to_xyz,
                       {{{{0.6624541811, 0.1340042065, 0.1561876870},
                          {0.2722287168, 0.6740817658, 0.0536895174},
                          {-0.0055746495, 0.0040607335, 1.0103391003}}}},
                       1e-9, "ACEScg");
    // SMPTE EG 432-1 (P3-D65).
    expect_matrix_near(rgb_space(ColorSpace::p3).to_xyz,
                       {{{{0.4866, 0.2657, 0.1982}, {0.2290, 0.6917, 0.0793},
                          {0.0000, 0.0451, 1.0439}}}},
                       1e-4, "P3");
    // Adobe RGB (1998) specification, 4.3.4.1 (D65 white, 5 decimals).
    expect_matrix_near(rgb_space(ColorSpace::adobe_rgb).to_xyz,
                       {{{{0.57667, 0.18556, 0.18823}, {0.29734, 0.62736, 0.07529},
                          {0.02703, 0.07069, 0.99134}}}},
                       2e-4, "Adobe RGB");
}

TEST(RgbSpace, WhiteMapsToWhiteAndMatricesInvert) {
    for (const RgbSpace& s : rgb_spaces()) {
        if (s.id == ColorSpace::cie_rgb_course) continue;  // its rounded matrix misses E: below
        const Vec3 w = s.to_xyz * Vec3{1, 1, 1};
        const Vec3 want = xy_to_xyz(s.primaries.white);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(w[std::size_t(k)], want[std::size_t(k)], 1e-12) << s.name;
        expect_matrix_near(s.to_xyz * s.from_xyz, Mat3::identity(), 1e-12, s.name.data());
    }
}

TEST(RgbSpace, CieRgbFromSpectralPrimariesReproducesTheClassicMatrix) {
    // XYZ -> CIE RGB of CIE 1931 (primaries 700, 546.1, 435.8 nm; equal-energy white).
    const Mat3 classic{{{{2.3647, -0.8966, -0.4681},
                         {-0.5152, 1.4264, 0.0887},
                         {0.0052, -0.0144, 1.0092}}}};
    expect_matrix_near(rgb_space(ColorSpace::cie_rgb).from_xyz, classic, 5e-4, "CIE RGB");
    // The adopted primaries lie on the spectral locus of the CMF table at their wavelengths.
    const double nm[3] = {700, 546.1, 435.8};
    for (int k = 0; k < 3; ++k) {
        const Chromaticity c = spectral_chromaticity(nm[k]);
        EXPECT_NEAR(c.x, kCieRgbPrimaries[k].x, 1e-4) << nm[k] << " nm";
        EXPECT_NEAR(c.y, kCieRgbPrimaries[k].y, 1e-4) << nm[k] << " nm";
    }
}

TEST(RgbSpace, CourseVariantDiffersFromTheClassicMatrixByUpTo0035) {
    const Mat3 classic = rgb_space(ColorSpace::cie_rgb).from_xyz;
    const Mat3 course = rgb_space(ColorSpace::cie_rgb_course).from_xyz;
    expect_matrix_near(course, course_cie_xyz_to_rgb(), 0, "course variant is the printed one");
    const double d = max_abs_difference(course, classic);
    EXPECT_GT(d, 0.030);  // the notes' rounding is not a 3-decimal rounding of the classic one
    EXPECT_LT(d, 0.036);
    // Where it shows: the course matrix maps E white (X = Y = Z) to R, G, B ≠ 1.
    const Vec3 e = course * Vec3{1, 1, 1};
    EXPECT_NEAR(e[0], 1.022, 1e-9);
    EXPECT_NEAR(e[1], 0.975, 1e-9);
}

TEST(RgbSpace, LookupByName) {
    for (const RgbSpace& s : rgb_spaces()) {
        ASSERT_NE(find_rgb_space(s.name), nullptr);
        EXPECT_EQ(find_rgb_space(s.name)->id, s.id);
    }
    EXPECT_EQ(find_rgb_space("sRGB"), nullptr);  // names are exact
}

TEST(Chromaticity, BradfordD65ToD50MatchesPublished) {
    // Lindbloom's Bradford D65 -> D50 matrix (7 decimals), computed from the XYZ whites
    // 0.95047/1.08883 and 0.96422/0.82521; the 4-decimal xy D50 white gives Z = 0.82510, which
    // moves entry (2,2) by 2.6e-4, hence the tolerance.
    const Mat3 published{{{{1.0478112, 0.0228866, -0.0501270},
                           {0.0295424, 0.9904844, -0.0170491},
                           {-0.0092345, 0.0150436, 0.7521316}}}};
    expect_matrix_near(bradford(kWhiteD65, kWhiteD50), published, 3e-4, "Bradford");
    const Vec3 d50 = bradford(kWhiteD65, kWhiteD50) * xy_to_xyz(kWhiteD65);
    const Vec3 want = xy_to_xyz(kWhiteD50);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(d50[std::size_t(k)], want[std::size_t(k)], 1e-12);
}

TEST(Chromaticity, XyyAndUvRoundTrips) {
    const Vec3 xyz{0.3, 0.45, 0.12};
    const Vec3 back = xyy_to_xyz(xyz_to_xyy(xyz));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[std::size_t(k)], xyz[std::size_t(k)], 1e-15);
    const Vec3 black = xyz_to_xyy({0, 0, 0});
    EXPECT_DOUBLE_EQ(black[0], kWhiteD65.x);
    EXPECT_DOUBLE_EQ(black[2], 0);
    const Chromaticity uv = xy_to_uv(kWhiteD65);  // CIE 15: D65 u' = 0.1978, v' = 0.4683
    EXPECT_NEAR(uv.x, 0.1978, 1e-4);
    EXPECT_NEAR(uv.y, 0.4683, 1e-4);
}

TEST(Spectral, TableAndInterpolation) {
    const auto cmf = cie1931_cmf();
    ASSERT_EQ(cmf.size(), 95u);
    EXPECT_EQ(cmf.front().wavelength_nm, 360);
    EXPECT_EQ(cmf.back().wavelength_nm, 830);
    EXPECT_DOUBLE_EQ(spectral_xyz(555)[1], 1.0);  // ȳ peaks at 555 nm with value 1
    // The 1 nm CIE table gives ȳ(546) = 0.9841 and x̄(436) = 0.3344: cubic interpolation of the
    // 5 nm table reproduces them to 2e-4.
    EXPECT_NEAR(spectral_xyz(546)[1], 0.984092, 2e-4);
    EXPECT_NEAR(spectral_xyz(436)[0], 0.334351, 2e-4);
    EXPECT_EQ(spectral_xyz(300)[1], 0);
    EXPECT_EQ(spectral_xyz(900)[0], 0);
}

TEST(Spectral, SpectralColoursNeedNegativeWeightsInEveryRgbSpace) {
    // As the course states: no three real primaries reach the spectral locus, so some
    // wavelength needs a negative amount of some primary in every RGB space (for CIE RGB the
    // exceptions are exactly its own primaries' wavelengths).
    for (const RgbSpace& s : rgb_spaces()) {
        int negative = 0;
        for (double nm = 400; nm <= 700; nm += 5) {
            const Vec3 rgb = s.from_xyz * spectral_xyz(nm);
            if (rgb[0] < -1e-9 || rgb[1] < -1e-9 || rgb[2] < -1e-9) ++negative;
        }
        EXPECT_GT(negative, 10) << s.name;
    }
    // 500 nm in CIE RGB: a large negative red weight (the classic r̄ dip).
    const Vec3 rgb = rgb_space(ColorSpace::cie_rgb).from_xyz * spectral_xyz(500);
    EXPECT_LT(rgb[0], -0.05);
}

}  // namespace
}  // namespace imgtool::color
