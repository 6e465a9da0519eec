// End-to-end tests of `imgtool quantize` and `imgtool bench quantize`: paletted PNG output that
// reads back to the reported palette size, the JSON report, depth reduction, the swatch, other
// output formats, and refusals of malformed options and inputs (clear message, exit code, no
// output file).
#include <set>

#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;

class QuantizeCli : public CliTest {
protected:
    bool exists(const std::string& name) const { return fs::exists(path(name)); }
    // Distinct colours of a decoded file.
    std::set<std::uint32_t> colors(const std::string& name) {
        auto img = read_image(path(name));
        EXPECT_TRUE(img.ok());
        std::set<std::uint32_t> s;
        if (!img) return s;
        const int ch = img->channels();
        for (int y = 0; y < img->height(); ++y) {
            const auto* p = img->row_as<std::uint8_t>(y);
            for (int x = 0; x < img->width(); ++x, p += ch) {
                std::uint32_t k = 0;
                for (int c = 0; c < ch; ++c) k = k << 8 | p[c];
                s.insert(k);
            }
        }
        return s;
    }
};

TEST_F(QuantizeCli, PalettedPngWithJsonReport) {
    auto r = imgtool({"quantize", kodim03(), "q.png", "--colors", "16", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    auto j = parse_json(r);
    ASSERT_TRUE(j.is_object()) << r;
    EXPECT_EQ(j["mode"], "palette");
    EXPECT_EQ(j["method"], "kmeans");
    EXPECT_EQ(j["palette_size"], 16);
    EXPECT_EQ(j["png_bit_depth"], 4);
    EXPECT_TRUE(j["paletted_png"].get<bool>());
    EXPECT_GT(j["psnr_db"].get<double>(), 20.0);
    EXPECT_LT(j["psnr_db"].get<double>(), 40.0);
    EXPECT_GT(j["delta_e00_mean"].get<double>(), 0.0);
    EXPECT_GE(j["seconds"].get<double>(), 0.0);
    const ImageInfo info = probe(path("q.png"));
    EXPECT_EQ(info.width, 768);
    EXPECT_EQ(colors("q.png").size(), 16u);
    // The file's bytes: bit depth 4 and colour type 3 (palette) in IHDR.
    const std::string bytes = read_bytes(path("q.png"));
    ASSERT_GT(bytes.size(), 26u);
    EXPECT_EQ(int(bytes[24]), 4);
    EXPECT_EQ(int(bytes[25]), 3);
    EXPECT_THAT(leftover_temporaries(scratch()), IsEmpty());
}

TEST_F(QuantizeCli, TextReportAndEveryMethodAndDither) {
    write_test_png(path("in.png"), 64, 48, 3);
    for (const char* m : {"kmeans", "median-cut", "octree", "popularity"}) {
        for (const char* d : {"none", "fs", "bayer4", "bayer8"}) {
            auto r = imgtool({"quantize", path("in.png"), "q.png", "--colors", "8", "--method", m,
                              "--dither", d});
            ASSERT_EQ(r.exit_code, 0) << r;
            EXPECT_THAT(r.out, StartsWith("q.png: ")) << r;
            EXPECT_THAT(r.out, HasSubstr(std::string("dither ") + d)) << r;
            EXPECT_THAT(r.out, HasSubstr(" dB")) << r;
            EXPECT_LE(colors("q.png").size(), 8u) << m << " " << d;
        }
    }
}

TEST_F(QuantizeCli, FewColourImageIsReproducedExactly) {
    write_test_png(path("few.png"), 32, 32, 3);
    // Reduce the test image to 5 colours first, then quantize that to 16: exact.
    ASSERT_EQ(imgtool({"quantize", path("few.png"), "five.png", "--colors", "5"}).exit_code, 0);
    auto r = imgtool({"quantize", "five.png", "again.png", "--colors", "16", "--dither", "fs", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    EXPECT_TRUE(j["exact"].get<bool>()) << r;
    EXPECT_EQ(j["psnr_db"], "inf") << r;
    EXPECT_TRUE(same_decoded_pixels(path("five.png"), path("again.png")));
}

TEST_F(QuantizeCli, AlphaGoesIntoTrns) {
    write_test_png(path("rgba.png"), 40, 30, 4);
    auto r = imgtool({"quantize", path("rgba.png"), "q.png", "--colors", "32", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(probe(path("q.png")).channels, 4);
    const std::string bytes = read_bytes(path("q.png"));
    EXPECT_NE(bytes.find("tRNS"), std::string::npos);
}

TEST_F(QuantizeCli, DepthReduction565) {
    auto r = imgtool({"quantize", kodim03(), "d.png", "--bits", "565", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    EXPECT_EQ(j["mode"], "depth");
    EXPECT_EQ(j["bits"], "565");
    EXPECT_GT(j["psnr_db"].get<double>(), 35.0);
    // Every pixel is a 565 colour expanded with rounding: R and B on 32 levels, G on 64.
    for (std::uint32_t k : colors("d.png")) {
        const int rr = int(k >> 16), g = int((k >> 8) & 255), b = int(k & 255);
        const int q5 = (rr * 31 * 2 + 255) / 510, q6 = (g * 63 * 2 + 255) / 510, qb = (b * 31 * 2 + 255) / 510;
        ASSERT_EQ(rr, (q5 * 510 + 31) / 62);
        ASSERT_EQ(g, (q6 * 510 + 63) / 126);
        ASSERT_EQ(b, (qb * 510 + 31) / 62);
    }
}

TEST_F(QuantizeCli, SwatchAndTruecolourAndOtherFormats) {
    auto r = imgtool({"quantize", kodim01(), "q.ppm", "--colors", "20", "--palette-out", "pal.png"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const ImageInfo pal = probe(path("pal.png"));
    EXPECT_EQ(pal.width, 16 * 16);
    EXPECT_EQ(pal.height, 2 * 16);
    EXPECT_EQ(probe(path("q.ppm")).format, "pnm");
    EXPECT_LE(colors("q.ppm").size(), 20u);
    auto t = imgtool({"quantize", kodim01(), "t.png", "--colors", "20", "--truecolor"});
    ASSERT_EQ(t.exit_code, 0) << t;
    EXPECT_EQ(int(read_bytes(path("t.png"))[25]), 2);  // colour type RGB
    EXPECT_TRUE(same_decoded_pixels(path("q.ppm"), path("t.png")));
}

TEST_F(QuantizeCli, SameOutputForAnyThreadCount) {
    ASSERT_EQ(imgtool({"quantize", kodim03(), "a.png", "--colors", "64", "--threads", "1"}).exit_code, 0);
    ASSERT_EQ(imgtool({"quantize", kodim03(), "b.png", "--colors", "64", "--threads", "3"}).exit_code, 0);
    EXPECT_EQ(read_bytes(path("a.png")), read_bytes(path("b.png")));
}

TEST_F(QuantizeCli, MalformedOptionsAreUsageErrors) {
    const std::vector<std::vector<std::string>> bad = {
        {"--colors", "0"},          {"--colors", "257"},         {"--colors", "many"},
        {"--method", "wu"},         {"--dither", "atkinson"},    {"--space", "hsv"},
        {"--bits", "99"},           {"--bits", "56"},            {"--bits", "565", "--colors", "16"},
        {"--bits", "565", "--palette-out", "p.png"}, {"--threads", "-1"}};
    for (const auto& extra : bad) {
        std::vector<std::string> args{"quantize", kodim03(), "out.png"};
        args.insert(args.end(), extra.begin(), extra.end());
        auto r = imgtool(args);
        EXPECT_EQ(r.exit_code, 2) << r;
        EXPECT_FALSE(r.err.empty()) << r;
        EXPECT_FALSE(exists("out.png")) << r;
        EXPECT_FALSE(exists("p.png")) << r;
    }
    auto r = imgtool({"quantize", kodim03(), "out.png", "--bits", "99"});
    EXPECT_THAT(r.err, HasSubstr("565")) << r;
}

TEST_F(QuantizeCli, BadInputsFailWithoutOutput) {
    auto missing = imgtool({"quantize", "nope.png", "out.png"});
    EXPECT_EQ(missing.exit_code, 1) << missing;
    EXPECT_THAT(missing.err, StartsWith("imgtool: error: nope.png")) << missing;
    write_bytes(path("junk.png"), "\x89PNG\r\n\x1a\nnot really");
    auto junk = imgtool({"quantize", "junk.png", "out.png"});
    EXPECT_EQ(junk.exit_code, 1) << junk;
    EXPECT_THAT(junk.err, HasSubstr("imgtool: error: ")) << junk;
    auto nodir = imgtool({"quantize", kodim03(), "no/such/dir/out.png", "--colors", "4"});
    EXPECT_EQ(nodir.exit_code, 1) << nodir;
    EXPECT_FALSE(exists("out.png"));
    EXPECT_THAT(leftover_temporaries(scratch()), IsEmpty());
}

TEST_F(QuantizeCli, HelpHasExamples) {
    auto r = imgtool({"quantize", "--help"});
    EXPECT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, HasSubstr("Examples:")) << r;
    EXPECT_THAT(r.out, HasSubstr("--bits 565")) << r;
}

TEST_F(QuantizeCli, BenchPrintsMethodsBesideLibimagequant) {
    write_test_png(path("small.png"), 48, 32, 3);
    auto r = imgtool({"bench", "quantize", path("small.png"), "--colors", "16", "--methods",
                      "kmeans,octree", "--dithers", "none", "--liq-speeds", "4", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    int ours = 0, liq = 0, target = 0;
    for (const std::string& line : r.out_lines()) {
        auto j = nlohmann::json::parse(line);
        EXPECT_EQ(j["area"], "quantize");
        EXPECT_EQ(j["operation"], "16/none");
        if (j["input"] == "target") {
            ++target;
            EXPECT_TRUE(j.contains("met"));
            continue;
        }
        if (j["input"] == "mean") continue;
        const std::string v = j["variant"];
        if (v == "liq-s4") {
            ++liq;
        } else {
            ++ours;
            EXPECT_TRUE(j.contains("reference")) << line;
            EXPECT_GT(j["measured"]["value"].get<double>(), 15.0) << line;
            EXPECT_GE(j["measured"]["runs"].get<int>(), 5) << line;
            EXPECT_TRUE(j.contains("delta_e00")) << line;
        }
    }
    EXPECT_EQ(ours, 2);
    EXPECT_EQ(liq, 1);
    EXPECT_EQ(target, 1);
    auto bad = imgtool({"bench", "quantize", path("small.png"), "--colors", "1"});
    EXPECT_EQ(bad.exit_code, 2) << bad;
}

}  // namespace
}  // namespace imgtool::clitest
