// End-to-end tests of `imgtool compare`: identical and lossy pairs, metric selection, the PSNR
// threshold and refusals.
#include <cmath>

#include "cli_run.hpp"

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

}  // namespace
}  // namespace imgtool::clitest
