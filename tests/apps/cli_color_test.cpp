// End-to-end tests of `imgtool color`, `imgtool gamut` and `imgtool compare --metric de2000`.
#include "cli_run.hpp"
#include "color/delta_e.hpp"
#include "color/lab.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;

class ColorCli : public CliTest {
protected:
    // A solid-colour 8-bit RGB PNG.
    std::string solid(const std::string& name, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
        auto img = Image::create(17, 9, 3, SampleType::uint8, ColorSpace::srgb);
        EXPECT_TRUE(img.ok());
        for (int y = 0; y < 9; ++y) {
            auto* row = img->row_as<std::uint8_t>(y);
            for (int x = 0; x < 17; ++x) row[3 * x] = r, row[3 * x + 1] = g, row[3 * x + 2] = b;
        }
        const std::string p = path(name);
        EXPECT_TRUE(write_image(p, img->view()).ok());
        return p;
    }
};

TEST_F(ColorCli, QueryPrintsEveryRequestedModel) {
    auto r = imgtool({"color", "255,128,0", "--from", "srgb8", "--to", "hls,hsv,xyz,lab,cmyk,rgb565"});
    ASSERT_EQ(r.exit_code, 0) << r;
    ASSERT_EQ(r.out_lines().size(), 6u) << r;
    EXPECT_THAT(r.out, HasSubstr("hls            H 30.118  L 0.500000  S 1.000000"));
    EXPECT_THAT(r.out, HasSubstr("rgb565         0xFC00 (64512)"));
    EXPECT_THAT(r.out, HasSubstr("cmyk           C 0.000000  M 0.498039  Y 1.000000  K 0.000000"));
    EXPECT_THAT(r.out, ::testing::Not(HasSubstr("out of gamut")));
}

TEST_F(ColorCli, JsonAndGamutFlags) {
    auto r = imgtool({"color", "0,1,0", "--from", "p3", "--to", "srgb,srgb8,rec2020", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    ASSERT_EQ(j["results"].size(), 3u) << r;
    EXPECT_EQ(j["results"][0]["space"], "srgb");
    EXPECT_FALSE(j["results"][0]["in_gamut"].get<bool>());
    EXPECT_LT(j["results"][0]["value"][0].get<double>(), -0.5);  // unclipped float
    EXPECT_EQ(j["results"][1]["value"][0].get<double>(), 0);     // clipped 8-bit
    EXPECT_TRUE(j["results"][2]["in_gamut"].get<bool>());
    EXPECT_FALSE(j["in_srgb_gamut"].get<bool>());
    // All 21 models by default.
    auto all = imgtool({"color", "0.5,0.5,0.5", "--from", "srgb", "--json"});
    EXPECT_EQ(parse_json(all)["results"].size(), 21u) << all;
}

TEST_F(ColorCli, BadInputIsAClearError) {
    auto r = imgtool({"color", "1,2,x", "--from", "srgb8"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("'x' is not a number"));
    r = imgtool({"color", "1,2,3", "--from", "hsl"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("unknown colour space 'hsl'"));
    EXPECT_THAT(r.err, HasSubstr("hls"));  // lists the known names
    r = imgtool({"color", "1,2,3", "--from", "cmyk"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("cmyk takes 4 component(s), got 3"));
    r = imgtool({"color", "0x1FFFF", "--from", "rgb565"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_EQ(r.out, "");
}

TEST_F(ColorCli, GamutDiagramAndReport) {
    const std::string out = path("diagram.png");
    auto r = imgtool({"gamut", "--spaces", "srgb,p3,printer", "--image", kodim03(), "--image-space",
                      "p3", "-o", out, "--size", "400", "--report", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    ASSERT_EQ(j["spaces"].size(), 3u);
    EXPECT_EQ(j["pixels"], 768 * 512);
    // Read as P3, kodim03's saturated pixels leave sRGB but never P3 itself.
    EXPECT_GT(j["spaces"][0]["outside_percent"].get<double>(), 1.0);
    EXPECT_EQ(j["spaces"][1]["outside_pixels"].get<int>(), 0);
    EXPECT_NEAR(j["spaces"][0]["area_xy"].get<double>(), 0.1121, 1e-4);
    const ImageInfo info = probe(out);
    EXPECT_EQ(info.width, 400);
    EXPECT_EQ(info.channels, 3);
    EXPECT_TRUE(leftover_temporaries(scratch()).empty());
    // Errors: unknown space, nothing to do, report without image.
    EXPECT_EQ(imgtool({"gamut", "--spaces", "srgb,nope", "-o", out}).exit_code, 1);
    EXPECT_EQ(imgtool({"gamut"}).exit_code, 1);
    EXPECT_EQ(imgtool({"gamut", "--report"}).exit_code, 1);
}

TEST_F(ColorCli, CompareDe2000OfSolidColours) {
    const std::string a = solid("a.png", 255, 0, 0), b = solid("b.png", 240, 10, 5);
    auto r = imgtool({"compare", a, b, "--metric", "de2000", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    const double want = color::delta_e2000(color::srgb8_to_lab(255, 0, 0), color::srgb8_to_lab(240, 10, 5));
    EXPECT_GT(want, 1);
    EXPECT_NEAR(j["de2000"]["mean"].get<double>(), want, 1e-6);
    EXPECT_NEAR(j["de2000"]["p95"].get<double>(), want, 1e-6);
    EXPECT_NEAR(j["de2000"]["max"].get<double>(), want, 1e-6);
    EXPECT_FALSE(j.contains("psnr_db"));
    auto text = imgtool({"compare", a, a, "--metric", "de2000"});
    EXPECT_THAT(text.out, HasSubstr("ΔE00    mean 0.0000, p95 0.0000, max 0.0000"));
    auto all = imgtool({"compare", kodim01(), kodim01(), "--json"});
    EXPECT_EQ(parse_json(all)["de2000"]["max"].get<double>(), 0) << all;
}

}  // namespace
}  // namespace imgtool::clitest
