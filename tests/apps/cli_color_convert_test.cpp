// End-to-end tests of `imgtool convert --from SPACE --to SPACE [--ocio-config FILE]`: values
// against the library's matrices and curves, tags, alpha, the config search order ($OCIO), and
// the errors for unknown spaces and bad configs (exit 1, no output file).
#include <cmath>
#include <cstdlib>

#include "cli_run.hpp"
#include "color/rgb_space.hpp"
#include "color/transfer.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

class ColorConvert : public CliTest {
protected:
    void SetUp() override {
        CliTest::SetUp();
        unsetenv("OCIO");  // the shipped config, whatever the caller's environment says
    }
};

// Max |a − b| over the RGB of two float images of equal shape (alpha skipped).
double max_rgb_diff(const Image& a, const Image& b) {
    double worst = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                const float* pa = a.row_as<float>(y) + std::size_t(x) * a.channels();
                const float* pb = b.row_as<float>(y) + std::size_t(x) * b.channels();
                worst = std::fmax(worst, std::fabs(double(pa[c]) - pb[c]));
            }
    return worst;
}

TEST_F(ColorConvert, SrgbPngToAcescgExrMatchesTheLibrary) {
    auto r = imgtool({"convert", kodim03(), path("k.exr"), "--from", "srgb", "--to", "acescg",
                      "--type", "float"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    auto src = read_image(kodim03());
    auto out = read_image(path("k.exr"));
    ASSERT_TRUE(src && out);
    EXPECT_EQ(out->color_space(), ColorSpace::acescg);
    EXPECT_EQ(probe(path("k.exr")).color_space, ColorSpace::acescg);
    ASSERT_EQ(out->type(), SampleType::float32);
    const color::Mat3 m = color::rgb_to_rgb_matrix(color::rgb_space(ColorSpace::srgb),
                                                   color::rgb_space(ColorSpace::acescg));
    const double* lin = color::srgb8_to_linear_table_f64();
    double worst = 0;
    for (int y = 0; y < src->height(); y += 7)
        for (int x = 0; x < src->width(); x += 5) {
            const std::uint8_t* p = src->row_as<std::uint8_t>(y) + 3 * x;
            const color::Vec3 ref = m * color::Vec3{lin[p[0]], lin[p[1]], lin[p[2]]};
            for (int c = 0; c < 3; ++c)
                worst = std::fmax(worst, std::fabs(out->row_as<float>(y)[3 * x + c] - ref[std::size_t(c)]));
        }
    EXPECT_LE(worst, 1e-5);
}

TEST_F(ColorConvert, RoundTripThroughRec2020GivesBackThe8BitImage) {
    ASSERT_EQ(imgtool({"convert", kodim01(), path("k.exr"), "--from", "srgb8", "--to", "rec2020",
                       "--type", "float"}).exit_code, 0);
    auto back = imgtool({"convert", path("k.exr"), path("k.png"), "--from", "rec2020", "--to", "srgb8"});
    ASSERT_EQ(back.exit_code, 0) << back;
    auto a = read_image(kodim01());
    auto b = read_image(path("k.png"));
    ASSERT_TRUE(a && b);
    EXPECT_EQ(b->type(), SampleType::uint8);  // srgb8 writes 8 bits
    EXPECT_EQ(b->color_space(), ColorSpace::srgb);
    int worst = 0;
    for (std::size_t i = 0; i < a->size_bytes(); ++i)
        worst = std::max(worst, std::abs(int(std::to_integer<int>(a->bytes()[i])) -
                                         int(std::to_integer<int>(b->bytes()[i]))));
    EXPECT_EQ(worst, 0);
}

TEST_F(ColorConvert, AlphaPassesThrough) {
    write_test_png(path("a.png"), 40, 8, 4);
    auto r = imgtool({"convert", path("a.png"), path("a.exr"), "--from", "srgb", "--to", "xyz",
                      "--type", "float"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto src = read_image(path("a.png"));
    auto out = read_image(path("a.exr"));
    ASSERT_TRUE(src && out);
    ASSERT_EQ(out->channels(), 4);
    for (int x = 0; x < 40; ++x)
        EXPECT_FLOAT_EQ(out->row_as<float>(3)[4 * x + 3], src->row_as<std::uint8_t>(3)[4 * x + 3] / 255.0f);
}

TEST_F(ColorConvert, OcioEnvironmentAndOptionChooseTheConfig) {
    // A config whose only non-reference space halves every value.
    write_bytes(path("half.ocio"),
                "ocio_profile_version: 2\n"
                "roles: {default: lin, reference: lin, scene_linear: lin}\n"
                "file_rules:\n  - !<Rule> {name: Default, colorspace: default}\n"
                "displays:\n  d:\n    - !<View> {name: v, colorspace: lin}\n"
                "colorspaces:\n"
                "  - !<ColorSpace> {name: lin}\n"
                "  - !<ColorSpace>\n    name: half\n"
                "    from_scene_reference: !<MatrixTransform> {matrix: [0.5, 0, 0, 0, 0, 0.5, 0, 0, "
                "0, 0, 0.5, 0, 0, 0, 0, 1]}\n");
    ASSERT_EQ(imgtool({"convert", kodim03(), path("f.exr"), "--type", "float"}).exit_code, 0);
    auto via_env = shell("OCIO=" + shell_quote(path("half.ocio")) + " \"$IMGTOOL\" convert " +
                         shell_quote(path("f.exr")) + " " + shell_quote(path("env.exr")) +
                         " --from lin --to half");
    ASSERT_EQ(via_env.exit_code, 0) << via_env;
    auto via_option = imgtool({"convert", path("f.exr"), path("opt.exr"), "--from", "lin", "--to",
                               "half", "--ocio-config", path("half.ocio")});
    ASSERT_EQ(via_option.exit_code, 0) << via_option;
    auto f = read_image(path("f.exr"));
    Image halved = f->clone();
    for (int y = 0; y < halved.height(); ++y)
        for (int i = 0; i < halved.width() * 3; ++i) halved.row_as<float>(y)[i] *= 0.5f;
    EXPECT_EQ(max_rgb_diff(*read_image(path("env.exr")), halved), 0);
    EXPECT_EQ(max_rgb_diff(*read_image(path("opt.exr")), halved), 0);
    // The shipped config has no space called "half".
    auto shipped = imgtool({"convert", path("f.exr"), path("no.exr"), "--from", "lin", "--to", "half"});
    EXPECT_EQ(shipped.exit_code, 1) << shipped;
}

TEST_F(ColorConvert, UnknownSpaceFailsWithTheListAndNoOutput) {
    auto r = imgtool({"convert", kodim03(), path("x.exr"), "--from", "srgb", "--to", "prophoto"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("unknown colour space 'prophoto'")) << r;
    EXPECT_THAT(r.err, HasSubstr("rec2020")) << r;  // the available names
    EXPECT_FALSE(fs::exists(path("x.exr")));
    EXPECT_THAT(leftover_temporaries(scratch()), IsEmpty());
}

TEST_F(ColorConvert, BadConfigFailsAndCreatesNoOutput) {
    auto missing = imgtool({"convert", kodim03(), path("x.exr"), "--from", "srgb", "--to", "xyz",
                            "--ocio-config", path("nowhere.ocio")});
    EXPECT_EQ(missing.exit_code, 1) << missing;
    EXPECT_THAT(missing.err, HasSubstr("nowhere.ocio")) << missing;
    EXPECT_THAT(missing.err, HasSubstr("does not exist")) << missing;
    write_bytes(path("broken.ocio"), "ocio_profile_version: 2\ncolorspaces: [{name: a\n");
    auto broken = imgtool({"convert", kodim03(), path("x.exr"), "--from", "srgb", "--to", "xyz",
                           "--ocio-config", path("broken.ocio")});
    EXPECT_EQ(broken.exit_code, 1) << broken;
    EXPECT_THAT(broken.err, HasSubstr("not a valid OpenColorIO config")) << broken;
    auto env_missing = shell("OCIO=/nonexistent/c.ocio \"$IMGTOOL\" convert " + shell_quote(kodim03()) +
                             " " + shell_quote(path("x.exr")) + " --from srgb --to xyz");
    EXPECT_EQ(env_missing.exit_code, 1) << env_missing;
    EXPECT_THAT(env_missing.err, HasSubstr("/nonexistent/c.ocio")) << env_missing;
    EXPECT_FALSE(fs::exists(path("x.exr")));
}

TEST_F(ColorConvert, FromWithoutToIsAUsageError) {
    auto r = imgtool({"convert", kodim03(), path("x.exr"), "--from", "srgb"});
    EXPECT_EQ(r.exit_code, 2) << r;
    auto s = imgtool({"convert", kodim03(), path("x.exr"), "--ocio-config", path("c.ocio")});
    EXPECT_EQ(s.exit_code, 2) << s;
    auto f = imgtool({"convert", path("none.exr"), path("x.exr"), "--from", "srgb8", "--to", "xyz"});
    EXPECT_EQ(f.exit_code, 1) << f;
}

}  // namespace
}  // namespace imgtool::clitest
