// End-to-end tests (JSON Lines: each record's extra figures at its top level) of
// `imgtool bench codec --lossless` with its reference coders (CharLS,
// libwebp, libjxl when built in: IMGTOOL_HAVE_* from tests/apps/CMakeLists.txt), the mean rows
// per kind of input, --plot and the default input set; and the FFV1 row of `bench seq`.
#include <set>

#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;

class BenchLossless : public CliTest {
protected:
    // Two tiny photographs-by-folder and one synthetic image, so that every reference runs fast.
    void make_inputs() {
        fs::create_directories(path("images"));
        fs::create_directories(path("synthetic"));
        write_test_png(path("images/a.png"), 40, 24, 3);
        write_test_png(path("images/b.png"), 32, 32, 3);
        write_test_png(path("synthetic/c.png"), 48, 20, 3);
    }
};

std::vector<std::string> expected_references() {
    std::vector<std::string> v{"png-6", "png-9", "zlib-9"};
#if IMGTOOL_HAVE_CHARLS
    v.push_back("jpeg-ls");
#endif
#if IMGTOOL_HAVE_WEBP
    v.push_back("webp");
#endif
#if IMGTOOL_HAVE_JXL
    v.push_back("jxl-e3");
    v.push_back("jxl-e7");
#endif
    return v;
}

TEST_F(BenchLossless, ReferenceRowsMeansPerKindJsonCsvAndPlot) {
    make_inputs();
    auto r = imgtool({"bench", "codec", "--lossless", path("images"), path("synthetic"), "--chains",
                      "lossless,diff+huffman", "--json", "--csv", path("out.csv"), "--plot", path("plot.svg")});
    ASSERT_EQ(r.exit_code, 0) << r;
    std::set<std::string> variants;
    std::map<std::string, int> images_of;  // mean row -> its image count
    for (const std::string& line : r.out_lines()) {
        const auto j = nlohmann::json::parse(line);
        const std::string input = j.value("input", "");
        variants.insert(j.value("variant", ""));
        EXPECT_GT(j.value("bits_per_pixel", 0.0), 0.0) << line;
        EXPECT_GT(j["measured"].value("value", 0.0), 0.0) << line;
        if (input.rfind("mean", 0) == 0) {
            images_of[input] = j.value("images", 0);
        } else {
            EXPECT_EQ(j.value("kind", ""), input.find("/synthetic/") != std::string::npos ? "synthetic" : "photo")
                << line;
        }
    }
    for (const std::string& v : expected_references()) EXPECT_TRUE(variants.count(v)) << "no row of " << v;
    EXPECT_TRUE(variants.count("lossless"));
    EXPECT_EQ(images_of["mean photo"], 2);
    EXPECT_EQ(images_of["mean synthetic"], 1);
    EXPECT_EQ(images_of["mean"], 3);

    const std::string csv = read_bytes(path("out.csv"));
    for (const std::string& v : expected_references()) EXPECT_THAT(csv, HasSubstr("," + v + ",")) << v;
    EXPECT_THAT(csv, HasSubstr("mean synthetic"));

    const std::string svg = read_bytes(path("plot.svg"));
    EXPECT_THAT(svg, HasSubstr("<svg"));
    EXPECT_THAT(svg, HasSubstr("imgtool chains and presets"));
    EXPECT_THAT(svg, HasSubstr("reference coders"));
    EXPECT_THAT(svg, HasSubstr("photographs: size vs encode speed"));
    EXPECT_THAT(svg, HasSubstr("photographs: size vs decode speed"));
    EXPECT_THAT(svg, HasSubstr("synthetic images: size vs encode speed"));
    EXPECT_THAT(svg, HasSubstr("MP/s"));
    for (const std::string& v : expected_references()) EXPECT_THAT(svg, HasSubstr(v)) << v;
}

TEST_F(BenchLossless, ReferencesCanBeChosenOrLeftOut) {
    make_inputs();
    auto r = imgtool({"bench", "codec", "--lossless", path("images/a.png"), "--chains", "rle", "--references",
                      "none", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    for (const std::string& line : r.out_lines())
        EXPECT_EQ(nlohmann::json::parse(line).value("variant", ""), "rle") << line;
    auto bad = imgtool({"bench", "codec", "--lossless", path("images/a.png"), "--references", "bogus"});
    EXPECT_EQ(bad.exit_code, 2) << bad;
    auto lossy = imgtool({"bench", "codec", "--lossy"});
    EXPECT_NE(lossy.exit_code, 0) << "--lossy has no default inputs: " << lossy;
}

// Without DIR_OR_FILES: data/images and data/synthetic under the working folder (here a link
// to the repository's data/), every file of both, and mean rows per kind.
TEST_F(BenchLossless, DefaultInputsAreThePhotographsAndTheSyntheticImages) {
    fs::create_directory_symlink(repo_path("data"), path("data"));
    auto r = imgtool({"bench", "codec", "--lossless", "--chains", "rle", "--references", "none", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    std::set<std::string> inputs;
    for (const std::string& line : r.out_lines()) inputs.insert(nlohmann::json::parse(line).value("input", ""));
    EXPECT_TRUE(inputs.count("data/images/kodim01.png")) << r;
    EXPECT_TRUE(inputs.count("data/synthetic/ui.png")) << r;
    EXPECT_TRUE(inputs.count("mean photo"));
    EXPECT_TRUE(inputs.count("mean synthetic"));
    for (const std::string& in : inputs) {
        if (in.rfind("mean", 0) != 0) {
            EXPECT_TRUE(fs::is_regular_file(path(in))) << in;
        }
    }
}

TEST_F(BenchLossless, SeqHasAnExactFfv1Row) {
#if !IMGTOOL_HAVE_AVCODEC
    GTEST_SKIP() << "built without libavcodec (libavcodec-dev)";
#endif
    auto r = imgtool({"bench", "seq", repo_path("data/sequence"), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    int rows = 0;
    for (const std::string& line : r.out_lines()) {
        const auto j = nlohmann::json::parse(line);
        if (j.value("variant", "") != "ffv1") continue;
        ++rows;
        EXPECT_EQ(j["measured"].value("name", ""), "libavcodec");
        EXPECT_EQ(j.value("max_abs_error", -1.0), 0.0);
        EXPECT_GT(j.value("bits_per_pixel", 0.0), 0.5);
        EXPECT_LT(j.value("bits_per_pixel", 9.0), 8.0);
    }
    EXPECT_EQ(rows, 2) << "encode and decode";
}

}  // namespace
}  // namespace imgtool::clitest
