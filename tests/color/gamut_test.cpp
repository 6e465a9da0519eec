// Gamut checks, mapping and areas.
#include <gtest/gtest.h>

#include "color/delta_e.hpp"
#include "color/gamut.hpp"
#include "color/lab.hpp"
#include "color/spectral.hpp"

namespace imgtool::color {
namespace {

const RgbSpace& srgb() { return rgb_space(ColorSpace::linear_srgb); }

TEST(Gamut, InsideOutsideAndDistance) {
    const Vec3 white = srgb().to_xyz * Vec3{1, 1, 1};
    EXPECT_TRUE(in_gamut(white, srgb()));
    EXPECT_NEAR(gamut_distance(white, srgb()), 0, 1e-12);  // on the surface
    EXPECT_NEAR(gamut_distance(srgb().to_xyz * Vec3{0.5, 0.5, 0.5}, srgb()), -0.5, 1e-12);
    const Vec3 p3_green = rgb_space(ColorSpace::p3).to_xyz * Vec3{0, 1, 0};
    EXPECT_FALSE(in_gamut(p3_green, srgb()));
    EXPECT_GT(gamut_distance(p3_green, srgb()), 0.2);  // linear sRGB red of P3 green ≈ −0.23
    EXPECT_TRUE(in_gamut(p3_green, rgb_space(ColorSpace::rec2020)));
    // Tolerance: a hair outside counts as inside only with slack.
    const Vec3 hair = srgb().to_xyz * Vec3{1 + 1e-7, 0.5, 0.5};
    EXPECT_FALSE(in_gamut(hair, srgb(), 1e-9));
    EXPECT_TRUE(in_gamut(hair, srgb(), 1e-6));
    // Every spectral colour lies outside every RGB space.
    for (const RgbSpace& s : rgb_spaces()) {
        if (s.id == ColorSpace::cie_rgb || s.id == ColorSpace::cie_rgb_course) continue;
        for (double nm = 420; nm <= 680; nm += 20)
            EXPECT_FALSE(in_gamut(spectral_xyz(nm), s)) << s.name << " " << nm;
    }
}

TEST(Gamut, ClipAndChromaMapping) {
    const Vec3 p3_green = rgb_space(ColorSpace::p3).to_xyz * Vec3{0, 0.8, 0};
    for (GamutMapping m : {GamutMapping::clip, GamutMapping::chroma}) {
        const Vec3 mapped = map_to_gamut(p3_green, srgb(), m);
        EXPECT_TRUE(in_gamut(mapped, srgb(), 1e-9));
    }
    // Chroma reduction keeps L* and hue, and lands on the gamut surface.
    const Vec3 before = lab_to_lch(xyz_to_lab(p3_green));
    const Vec3 mapped = map_to_gamut(p3_green, srgb(), GamutMapping::chroma);
    const Vec3 after = lab_to_lch(xyz_to_lab(mapped));
    EXPECT_NEAR(after[0], before[0], 1e-9);
    EXPECT_NEAR(after[2], before[2], 1e-9);
    EXPECT_LT(after[1], before[1]);
    EXPECT_NEAR(gamut_distance(mapped, srgb()), 0, 1e-9);
    // Clipping changes hue; chroma mapping is closer in hue by construction.
    const Vec3 clipped = lab_to_lch(xyz_to_lab(map_to_gamut(p3_green, srgb(), GamutMapping::clip)));
    EXPECT_GT(std::fabs(clipped[2] - before[2]), std::fabs(after[2] - before[2]));
    // In-gamut colours are untouched; lightness beyond white maps to white.
    const Vec3 grey = srgb().to_xyz * Vec3{0.2, 0.3, 0.4};
    EXPECT_EQ(map_to_gamut(grey, srgb(), GamutMapping::chroma), grey);
    const Vec3 bright = map_to_gamut({2, 2.2, 2.3}, srgb(), GamutMapping::chroma);
    EXPECT_TRUE(in_gamut(bright, srgb()));
}

TEST(Gamut, Areas) {
    const double a709 = gamut_area_xy(rgb_space(ColorSpace::srgb));
    EXPECT_NEAR(a709, 0.1121, 1e-4);  // ½|(0.30−0.64)(0.06−0.33) − (0.15−0.64)(0.60−0.33)|
    EXPECT_GT(gamut_area_xy(rgb_space(ColorSpace::p3)), a709);
    EXPECT_GT(gamut_area_xy(rgb_space(ColorSpace::rec2020)), gamut_area_xy(rgb_space(ColorSpace::p3)));
    EXPECT_GT(gamut_area_uv(rgb_space(ColorSpace::rec2020)), gamut_area_uv(rgb_space(ColorSpace::srgb)));
    EXPECT_NEAR(polygon_area({{0, 0}, {1, 0}, {0, 1}}), 0.5, 1e-15);
}

TEST(Gamut, PrinterModel) {
    PrinterModel p = PrinterModel::typical();
    const Vec3 paper = printer_xyz(p, 0, 0, 0);
    EXPECT_EQ(paper, p.primaries[0]);
    EXPECT_EQ(printer_xyz(p, 1, 1, 1), p.primaries[7]);
    // Dot gain darkens a 50 % tint: with g = 0.15 the printed coverage is 0.65.
    const double y_gain = printer_xyz(p, 0.5, 0, 0)[1];
    p.dot_gain = 0;
    const double y_none = printer_xyz(p, 0.5, 0, 0)[1];
    EXPECT_LT(y_gain, y_none);
    p.dot_gain = 0.15;
    const auto outline = printer_gamut_xy(p);
    EXPECT_GE(outline.size(), 6u);
    const double area = polygon_area(outline);
    EXPECT_GT(area, 0.02);
    // A CMY press covers less than sRGB here, but reaches cyans that sRGB cannot.
    EXPECT_LT(area, gamut_area_xy(rgb_space(ColorSpace::srgb)));
}

}  // namespace
}  // namespace imgtool::color
