// End-to-end tests of `imgtool compare`: identical and lossy pairs, metric selection, the PSNR
// threshold and refusals; colour spaces: B brought into A's tagged space, --space, untagged
// pairs, ΔE00 from each image's own tag (a rendered EXR/PNG pair, Sharma's CIEDE2000 pairs).
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "cli_run.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/metrics.hpp"
#include "color/lab.hpp"
#include "color/transfer.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

class Compare : public CliTest {
protected:
    // kodim01 saved as JPEG at quality 50 (in-process: the convert command has its own tests).
    std::string jpeg_q50() {
        const std::string jpg = path("kodim01-q50.jpg");
        if (!fs::exists(jpg)) save_as(kodim01(), jpg, 0, 50);
        return jpg;
    }
};

TEST_F(Compare, IdenticalFilesHaveInfinitePsnr) {
    auto r = imgtool({"compare", kodim01(), kodim01(), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    auto j = parse_json(r);
    EXPECT_EQ(j.value("psnr_db", nlohmann::json()), "inf") << r;
    EXPECT_EQ(j.value("mse", -1.0), 0.0) << r;
    EXPECT_EQ(j.value("max_abs_error", -1.0), 0.0) << r;
    EXPECT_DOUBLE_EQ(j.value("ssim", 0.0), 1.0) << r;
    EXPECT_EQ(j.value("width", 0), 768);
    EXPECT_EQ(j.value("height", 0), 512);
    EXPECT_EQ(j.value("channels", 0), 3);
    EXPECT_EQ(j.value("a", ""), kodim01());
    ASSERT_TRUE(j.contains("channels_detail")) << r;
    for (const char* c : {"R", "G", "B"}) {
        EXPECT_EQ(j["channels_detail"][c].value("psnr_db", nlohmann::json()), "inf") << c;
    }
}

TEST_F(Compare, IdenticalFilesInTextMode) {
    auto r = imgtool({"compare", kodim01(), kodim01()});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, StartsWith("PSNR    inf dB")) << r;
    EXPECT_THAT(r.out, HasSubstr("SSIM    1.000000")) << r;
}

TEST_F(Compare, JpegQ50HasPlausiblePsnrAndSsim) {
    auto r = imgtool({"compare", kodim01(), jpeg_q50(), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    ASSERT_TRUE(j.contains("psnr_db") && j["psnr_db"].is_number()) << r;
    const double psnr = j["psnr_db"].get<double>();
    EXPECT_TRUE(std::isfinite(psnr)) << r;
    EXPECT_GT(psnr, 25.0) << r;
    EXPECT_LT(psnr, 45.0) << r;
    ASSERT_TRUE(j.contains("ssim") && j["ssim"].is_number()) << r;
    const double s = j["ssim"].get<double>();
    EXPECT_GT(s, 0.7) << r;
    EXPECT_LT(s, 1.0) << r;
    EXPECT_GT(j.value("mse", 0.0), 0.0) << r;
    EXPECT_GT(j.value("max_abs_error", 0.0), 0.0) << r;
    // PSNR agrees with MSE for 8-bit samples: 10 log10(255² / MSE).
    EXPECT_NEAR(psnr, 10 * std::log10(255.0 * 255.0 / j.value("mse", 1.0)), 1e-6) << r;
}

TEST_F(Compare, MetricPsnrPrintsOnlyThePsnrLine) {
    auto r = imgtool({"compare", kodim01(), jpeg_q50(), "--metric", "psnr"});
    ASSERT_EQ(r.exit_code, 0) << r;
    ASSERT_EQ(r.out_lines().size(), 1u) << r;
    EXPECT_THAT(r.out_lines()[0], StartsWith("PSNR ")) << r;
    EXPECT_THAT(r.out_lines()[0], HasSubstr(" dB")) << r;
}

TEST_F(Compare, MetricSsimPrintsOnlyTheSsimLine) {
    auto r = imgtool({"compare", kodim01(), jpeg_q50(), "--metric", "ssim"});
    ASSERT_EQ(r.exit_code, 0) << r;
    ASSERT_EQ(r.out_lines().size(), 1u) << r;
    EXPECT_THAT(r.out_lines()[0], StartsWith("SSIM ")) << r;
}

TEST_F(Compare, MetricSelectsJsonFields) {
    auto psnr = imgtool({"compare", kodim01(), jpeg_q50(), "--metric", "psnr", "--json"});
    ASSERT_EQ(psnr.exit_code, 0) << psnr;
    auto jp = parse_json(psnr);
    EXPECT_TRUE(jp.contains("psnr_db")) << psnr;
    EXPECT_FALSE(jp.contains("ssim")) << psnr;
    EXPECT_FALSE(jp.contains("max_abs_error")) << psnr;

    auto ssim = imgtool({"compare", kodim01(), jpeg_q50(), "--metric", "ssim", "--json"});
    ASSERT_EQ(ssim.exit_code, 0) << ssim;
    auto js = parse_json(ssim);
    EXPECT_TRUE(js.contains("ssim")) << ssim;
    EXPECT_FALSE(js.contains("psnr_db")) << ssim;
    EXPECT_FALSE(js.contains("mse")) << ssim;
}

TEST_F(Compare, FailBelowPsnrAboveTheValueExitsOne) {
    auto r = imgtool({"compare", kodim01(), jpeg_q50(), "--fail-below-psnr", "60"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("below the threshold")) << r;
    EXPECT_THAT(r.err, HasSubstr("60")) << r;
    EXPECT_THAT(r.out, HasSubstr("PSNR")) << "the figures are still printed" << r;

    auto json = imgtool({"compare", kodim01(), jpeg_q50(), "--fail-below-psnr", "60", "--json"});
    EXPECT_EQ(json.exit_code, 1) << json;
    auto j = parse_json(json);
    EXPECT_EQ(j.value("pass", true), false) << json;
    EXPECT_EQ(j.value("threshold_psnr_db", 0.0), 60.0) << json;
}

TEST_F(Compare, FailBelowPsnrBelowTheValueExitsZero) {
    auto r = imgtool({"compare", kodim01(), jpeg_q50(), "--fail-below-psnr", "20", "--json"});
    EXPECT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    auto j = parse_json(r);
    EXPECT_EQ(j.value("pass", false), true) << r;
}

TEST_F(Compare, FailBelowPsnrPassesForIdenticalImages) {
    auto r = imgtool({"compare", kodim01(), kodim01(), "--fail-below-psnr", "1000"});
    EXPECT_EQ(r.exit_code, 0) << "inf dB is above any threshold" << r;
}

TEST_F(Compare, FailBelowPsnrWithMetricSsimStillChecksPsnr) {
    auto r = imgtool(
        {"compare", kodim01(), jpeg_q50(), "--metric", "ssim", "--fail-below-psnr", "60"});
    EXPECT_EQ(r.exit_code, 1) << r;
    auto ok = imgtool(
        {"compare", kodim01(), jpeg_q50(), "--metric", "ssim", "--fail-below-psnr", "20"});
    EXPECT_EQ(ok.exit_code, 0) << ok;
}

TEST_F(Compare, SizeMismatchNamesBothSizes) {
    write_test_png(path("small.png"), 10, 10, 3);
    auto r = imgtool({"compare", kodim01(), path("small.png")});
    EXPECT_EQ(r.exit_code, 1) << r;
    ASSERT_EQ(r.err_lines().size(), 1u) << r;
    EXPECT_THAT(r.err, HasSubstr("768x512")) << r;
    EXPECT_THAT(r.err, HasSubstr("10x10")) << r;
    EXPECT_EQ(r.out, "") << r;
}

TEST_F(Compare, ChannelMismatchFails) {
    save_as(kodim01(), path("gray.png"), 1);
    auto r = imgtool({"compare", kodim01(), path("gray.png")});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("768x512x3")) << r;
    EXPECT_THAT(r.err, HasSubstr("768x512x1")) << r;
}

TEST_F(Compare, DifferentSampleTypesAreComparedInFloat) {
    save_as(kodim01(), path("k.exr"));  // OpenEXR stores float
    ASSERT_EQ(probe(path("k.exr")).type, SampleType::float32);
    auto r = imgtool({"compare", kodim01(), path("k.exr"), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    EXPECT_EQ(j.value("sample_type", ""), "float") << r;
    EXPECT_EQ(j.value("peak", 0.0), 1.0) << r;
    EXPECT_EQ(j.value("psnr_db", nlohmann::json()), "inf") << r;
}

TEST_F(Compare, MissingFileFailsNamingIt) {
    const std::string missing = path("missing.png");
    auto first = imgtool({"compare", missing, kodim01()});
    EXPECT_EQ(first.exit_code, 1) << first;
    EXPECT_THAT(first.err, HasSubstr(missing)) << first;
    auto second = imgtool({"compare", kodim01(), missing, "--json"});
    EXPECT_EQ(second.exit_code, 1) << second;
    EXPECT_THAT(second.err, HasSubstr(missing)) << second;
}


// ---- colour spaces ----------------------------------------------------------------------------

class CompareSpaces : public CliTest {
protected:
    // A w×h RGB float image from a function of the pixel index, tagged `cs`, written to `name`.
    template <class F>
    std::string float_image(const std::string& name, int w, int h, ColorSpace cs, F value) {
        auto img = Image::create(w, h, 3, SampleType::float32, cs);
        EXPECT_TRUE(img.ok());
        if (!img.ok()) return {};
        for (int y = 0; y < h; ++y) {
            float* row = img->row_as<float>(y);
            for (int x = 0; x < w; ++x) {
                const std::array<double, 3> v = value(y * w + x);
                for (int c = 0; c < 3; ++c) row[3 * x + c] = float(v[std::size_t(c)]);
            }
        }
        const std::string file = path(name);
        EXPECT_TRUE(write_image(file, img->view()).ok()) << file;
        return file;
    }

    // The same samples with another tag (in-process, for the untagged and re-tagged cases).
    std::string retagged(const std::string& src, const std::string& name, ColorSpace cs) {
        auto img = read_image(src);
        EXPECT_TRUE(img.ok()) << src;
        if (!img.ok()) return {};
        img->set_color_space(cs);
        const std::string file = path(name);
        EXPECT_TRUE(write_image(file, img->view()).ok()) << file;
        return file;
    }

    // The whitted scene rendered at 160×120 as linear EXR and as 8-bit sRGB PNG.
    void render_pair(std::string& exr, std::string& png) {
        exr = path("render.exr");
        png = path("render.png");
        for (const std::string& out : {exr, png}) {
            auto r = imgtool({"render", repo_path("data/scenes/whitted.json"), "-o", out,
                              "--width", "160", "--height", "120"});
            ASSERT_EQ(r.exit_code, 0) << r;
        }
        ASSERT_EQ(probe(exr).color_space, ColorSpace::linear_srgb);
        ASSERT_EQ(probe(png).color_space, ColorSpace::srgb);
    }
};

// The issue's case: the same frame as linear-srgb EXR and sRGB PNG differs only by 8-bit
// rounding (and half-float storage) once B is brought into A's space.
TEST_F(CompareSpaces, RenderedExrAndPngAreTheSameColours) {
    std::string exr, png;
    render_pair(exr, png);
    auto r = imgtool({"compare", exr, png, "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    auto j = parse_json(r);
    EXPECT_EQ(j.value("space", ""), "linear-srgb") << r;
    EXPECT_EQ(j.value("space_from", ""), "a") << r;
    EXPECT_EQ(j.value("converted", nlohmann::json()), nlohmann::json::array({"b"})) << r;
    EXPECT_EQ(j.value("a_color_space", ""), "linear-srgb") << r;
    EXPECT_EQ(j.value("b_color_space", ""), "srgb") << r;
    EXPECT_EQ(j.value("sample_type", ""), "float") << r;
    EXPECT_EQ(j.value("peak", 0.0), 1.0) << r;
    ASSERT_TRUE(j.contains("psnr_db") && j["psnr_db"].is_number()) << r;
    EXPECT_GE(j["psnr_db"].get<double>(), 45.0) << r;
    EXPECT_GT(j.value("ssim", 0.0), 0.999) << r;
    ASSERT_TRUE(j.contains("de2000")) << r;
    EXPECT_LT(j["de2000"].value("mean", 99.0), 0.5) << r;
    EXPECT_EQ(j["de2000"].value("a_read_as", ""), "linear-srgb") << r;
    EXPECT_EQ(j["de2000"].value("b_read_as", ""), "srgb") << r;

    // The other way round: the EXR is converted into the PNG's (encoded, float) space.
    auto back = imgtool({"compare", png, exr, "--json"});
    ASSERT_EQ(back.exit_code, 0) << back;
    auto jb = parse_json(back);
    EXPECT_EQ(jb.value("space", ""), "srgb") << back;
    EXPECT_EQ(jb.value("converted", nlohmann::json()), nlohmann::json::array({"b"})) << back;
    EXPECT_EQ(jb.value("sample_type", ""), "float") << back;
    EXPECT_GE(jb.value("psnr_db", 0.0), 45.0) << back;
    EXPECT_LT(jb["de2000"].value("mean", 99.0), 0.5) << back;

    // Text mode names the space and the conversion.
    auto text = imgtool({"compare", exr, png});
    ASSERT_EQ(text.exit_code, 0) << text;
    EXPECT_THAT(text.out, StartsWith("space   linear-srgb (B converted from srgb)\n")) << text;
    EXPECT_THAT(text.out, HasSubstr("; peak 1, in linear-srgb)")) << text;
}

// --space picks the space of PSNR and friends for both images; ΔE00 does not depend on it.
TEST_F(CompareSpaces, SpaceOptionChangesTheComparisonSpace) {
    std::string exr, png;
    render_pair(exr, png);
    auto lin = imgtool({"compare", exr, png, "--json"});
    auto enc = imgtool({"compare", exr, png, "--space", "srgb", "--json"});
    auto u8 = imgtool({"compare", exr, png, "--space", "srgb8", "--json"});
    for (const RunResult* r : {&lin, &enc, &u8}) ASSERT_EQ(r->exit_code, 0) << *r;
    auto jl = parse_json(lin), je = parse_json(enc), j8 = parse_json(u8);
    EXPECT_EQ(je.value("space", ""), "srgb") << enc;
    EXPECT_EQ(je.value("space_from", ""), "option") << enc;
    EXPECT_EQ(je.value("converted", nlohmann::json()), nlohmann::json::array({"a"})) << enc;
    EXPECT_EQ(je.value("sample_type", ""), "float") << enc;
    EXPECT_EQ(j8.value("space", ""), "srgb8") << u8;
    EXPECT_EQ(j8.value("sample_type", ""), "uint8") << u8;
    EXPECT_EQ(j8.value("peak", 0.0), 255.0) << u8;
    // Different spaces give different errors. The largest ones are the EXR's highlights above
    // 1.0, which the PNG clips: compared unclipped, 1.5 against 1.0 in linear light is 0.5, but
    // only srgb(1.5) − 1 = 0.19 in encoded values.
    const double mse_lin = jl.value("mse", 0.0), mse_enc = je.value("mse", 0.0);
    EXPECT_GT(mse_lin, 0.0) << lin;
    EXPECT_GT(mse_enc, 0.0) << enc;
    EXPECT_GT(jl.value("max_abs_error", 0.0), 0.3) << lin;
    EXPECT_LT(je.value("max_abs_error", 1.0), 0.6 * jl.value("max_abs_error", 0.0)) << enc;
    EXPECT_GT(je.value("psnr_db", 0.0), jl.value("psnr_db", 0.0)) << lin << enc;
    // In 8-bit sRGB (clamped, rounded) the EXR gives exactly the PNG's codes: the renderer
    // encodes its PNG the same way.
    EXPECT_EQ(j8.value("max_abs_error", 99.0), 0.0) << u8;
    EXPECT_EQ(j8.value("psnr_db", nlohmann::json()), "inf") << u8;
    EXPECT_EQ(j8.value("converted", nlohmann::json()), nlohmann::json::array({"a"})) << u8;
    for (const nlohmann::json* j : {&je, &j8})
        EXPECT_DOUBLE_EQ((*j)["de2000"].value("mean", -1.0), jl["de2000"].value("mean", -2.0));

    auto text = imgtool({"compare", exr, png, "--space", "srgb"});
    EXPECT_THAT(text.out, StartsWith("space   srgb (A converted from linear-srgb)\n")) << text;

    auto bad = imgtool({"compare", exr, png, "--space", "lab"});
    EXPECT_EQ(bad.exit_code, 2) << bad;
    auto unknown = imgtool({"compare", exr, png, "--space", "nope"});
    EXPECT_EQ(unknown.exit_code, 2) << unknown;
}

// Two untagged images: stored values compared as they are (as before tags were used), ΔE00
// read as sRGB, no warning; an untagged image next to a tagged one is read in the other's space.
TEST_F(CompareSpaces, UntaggedImagesKeepTheOldAssumption) {
    std::string exr, png;
    render_pair(exr, png);
    const std::string ua = retagged(exr, "a-untagged.exr", ColorSpace::unknown);
    const std::string ub = retagged(png, "b-untagged.png", ColorSpace::unknown);
    ASSERT_EQ(probe(ua).color_space, ColorSpace::unknown);
    ASSERT_EQ(probe(ub).color_space, ColorSpace::unknown);
    auto r = imgtool({"compare", ua, ub, "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    auto j = parse_json(r);
    EXPECT_EQ(j.value("space", ""), "unknown") << r;
    EXPECT_EQ(j.value("space_from", ""), "untagged") << r;
    EXPECT_EQ(j.value("converted", nlohmann::json()), nlohmann::json::array()) << r;
    EXPECT_EQ(j["de2000"].value("a_read_as", ""), "srgb") << r;
    // The raw numbers: linear values against encoded ones differ a lot (the issue's 13.8 dB).
    EXPECT_LT(j.value("psnr_db", 99.0), 25.0) << r;
    EXPECT_GT(j["de2000"].value("mean", 0.0), 5.0) << r;
    // Same as the stored samples compared in float by the library.
    auto a = read_image(ua), b = read_image(ub);
    ASSERT_TRUE(a.ok() && b.ok());
    auto fb = convert_type(b->view(), SampleType::float32);
    ASSERT_TRUE(fb.ok());
    auto st = error_stats(a->view(), fb->view());
    ASSERT_TRUE(st.ok());
    EXPECT_DOUBLE_EQ(j.value("mse", -1.0), st->mse) << r;
    auto text = imgtool({"compare", ua, ub, "--metric", "psnr"});
    EXPECT_THAT(text.out, HasSubstr("; peak 1)")) << text;
    EXPECT_EQ(text.out_lines().size(), 1u) << text;

    // Untagged B next to linear-srgb A: read as linear-srgb (stored values), with a warning.
    auto mixed = imgtool({"compare", exr, ub, "--json"});
    ASSERT_EQ(mixed.exit_code, 0) << mixed;
    EXPECT_THAT(mixed.err, HasSubstr("has no colour-space tag; read as linear-srgb")) << mixed;
    auto jm = parse_json(mixed);
    EXPECT_EQ(jm.value("space", ""), "linear-srgb") << mixed;
    EXPECT_EQ(jm.value("converted", nlohmann::json()), nlohmann::json::array()) << mixed;
    EXPECT_EQ(jm["de2000"].value("b_read_as", ""), "linear-srgb") << mixed;
    EXPECT_DOUBLE_EQ(jm.value("mse", -1.0), st->mse) << mixed;

    // --space also applies to untagged images (read as sRGB): the pair becomes comparable only
    // if the EXR's samples are sRGB-encoded, which they are not, so still far apart.
    auto sp = imgtool({"compare", ua, ub, "--space", "linear-srgb", "--json"});
    ASSERT_EQ(sp.exit_code, 0) << sp;
    auto js = parse_json(sp);
    EXPECT_EQ(js.value("converted", nlohmann::json()), nlohmann::json::array({"a", "b"})) << sp;

    auto help = imgtool({"compare", "--help"});
    EXPECT_THAT(help.out, HasSubstr("untagged")) << help;
    EXPECT_THAT(help.out, HasSubstr("--space")) << help;
}

// Sharma, Wu & Dalal (2005), Table 1: each L*a*b* pair as one pixel of two linear-srgb float
// EXR images (out-of-gamut values stay in float); ΔE00 per pixel through --delta-e-map.
// Pairs 10 and 14 lie exactly on CIEDE2000's discontinuity (Δh = 180°, where the next pair is
// 0.04 / 0.06 away): the float samples could put them on either side; they land on the published
// one (deviation 2.8e-5 and 2.7e-5; 4.6e-5 is the largest of all 34).
TEST_F(CompareSpaces, SharmaPairsThroughTheCli) {
    std::ifstream in(repo_path("tests/color/data/ciede2000_sharma2005.csv"));
    ASSERT_TRUE(in) << "missing Sharma data";
    std::vector<std::array<double, 7>> rows;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::array<double, 7> v{};
        std::istringstream ls(line);
        char comma;
        for (std::size_t i = 0; i < 7; ++i) {
            ls >> v[i];
            if (i < 6) ls >> comma;
        }
        ASSERT_TRUE(ls) << line;
        rows.push_back(v);
    }
    ASSERT_EQ(rows.size(), 34u);
    const int n = int(rows.size());
    auto linear = [&](std::size_t first) {
        return [&rows, first](int i) {
            const auto& r = rows[std::size_t(i)];
            const color::Vec3 lab{r[first], r[first + 1], r[first + 2]};
            const auto enc = color::lab_to_srgb(lab);
            return std::array<double, 3>{color::srgb_decode(enc[0]), color::srgb_decode(enc[1]),
                                         color::srgb_decode(enc[2])};
        };
    };
    const std::string a = float_image("sharma1.exr", n, 1, ColorSpace::linear_srgb, linear(0));
    const std::string b = float_image("sharma2.exr", n, 1, ColorSpace::linear_srgb, linear(3));
    auto r = imgtool({"compare", a, b, "--delta-e-map", path("de.exr"), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    EXPECT_EQ(j["de2000"].value("map", ""), path("de.exr")) << r;
    auto map = read_image(path("de.exr"));
    ASSERT_TRUE(map.ok());
    ASSERT_EQ(map->width(), n);
    ASSERT_EQ(map->channels(), 1);
    ASSERT_EQ(map->type(), SampleType::float32);
    double sum = 0, worst = 0;
    for (int i = 0; i < n; ++i) {
        const double got = map->row_as<float>(0)[i], want = rows[std::size_t(i)][6];
        EXPECT_NEAR(got, want, 1e-3) << "pair " << i + 1;
        worst = std::max(worst, std::fabs(got - want));
        sum += want;
    }
    RecordProperty("max_abs_deviation", std::to_string(worst));
    EXPECT_NEAR(j["de2000"].value("mean", 0.0), sum / n, 1e-3) << r;

    // A map needs a float format.
    auto png = imgtool({"compare", a, b, "--delta-e-map", path("de.png")});
    EXPECT_EQ(png.exit_code, 1) << png;
    EXPECT_THAT(png.err, HasSubstr("float")) << png;
    EXPECT_FALSE(fs::exists(path("de.png")));
}

}  // namespace
}  // namespace imgtool::clitest
