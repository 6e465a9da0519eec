// End-to-end tests of the imgtool binary: top-level usage (help, version, usage errors) and
// `imgtool info`. convert, compare, bench and demo are in cli_*_test.cpp.
#include <random>

#include <cstdlib>

#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

// ---------------------------------------------------------------------------------------------
// Usage: help, version, usage errors (exit 2).

class Usage : public CliTest {};

TEST_F(Usage, HelpPrintsUsageSubcommandsAndExamples) {
    auto r = imgtool({"--help"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, HasSubstr("Usage: imgtool")) << r;
    for (const char* sub : {"info", "convert", "compare", "bench", "demo"}) {
        EXPECT_THAT(r.out, HasSubstr(std::string("\n  ") + sub + " ")) << sub << r;
    }
    EXPECT_THAT(r.out, HasSubstr("Examples:")) << r;
    EXPECT_EQ(r.err, "") << r;
}

TEST_F(Usage, VersionPrintsTheProjectVersion) {
    auto r = imgtool({"--version"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.out_lines().at(0), "imgtool " IMGTOOL_EXPECTED_VERSION) << r;
    // The second line names the rasterizer's kernel level, detected and chosen.
    ASSERT_EQ(r.out_lines().size(), 2u) << r;
    EXPECT_THAT(r.out_lines()[1], ::testing::MatchesRegex("rasterizer kernels: detected (scalar|sse2|avx2), using (scalar|sse2|avx2) .*"));
    EXPECT_EQ(r.err, "") << r;
    ::setenv("IMGTOOL_RASTER_SIMD", "scalar", 1);  // inherited by the child process
    auto scalar = imgtool({"--version"});
    ::unsetenv("IMGTOOL_RASTER_SIMD");
    EXPECT_THAT(scalar.out, ::testing::HasSubstr("using scalar")) << scalar;
}

// (CLI11 expands one level: the options of `bench io` are not listed, only the area.)
TEST_F(Usage, HelpAllListsTheSubcommandsOptions) {
    auto r = imgtool({"--help-all"});
    ASSERT_EQ(r.exit_code, 0) << r;
    for (const char* opt : {"--json", "--type", "--channels", "--quality", "--metric",
                            "--fail-below-psnr", "--data", "--out", "\n    io "}) {
        EXPECT_THAT(r.out, HasSubstr(opt)) << opt << r;
    }
}

// Every subcommand's --help exits 0 and ends with its examples.
class SubcommandHelp : public CliTest,
                       public ::testing::WithParamInterface<std::vector<std::string>> {};

TEST_P(SubcommandHelp, ExitsZeroWithUsageAndExamples) {
    std::vector<std::string> args = GetParam();
    std::string usage = "Usage: imgtool";
    for (const auto& a : args) usage += " " + a;
    args.push_back("--help");
    auto r = imgtool(args);
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, HasSubstr(usage)) << r;
    EXPECT_THAT(r.out, HasSubstr("Examples:")) << r;
    EXPECT_THAT(r.out, HasSubstr("imgtool " + GetParam().front())) << "an example uses it" << r;
    EXPECT_EQ(r.err, "") << r;
}

INSTANTIATE_TEST_SUITE_P(
    All, SubcommandHelp,
    ::testing::Values(std::vector<std::string>{"info"}, std::vector<std::string>{"convert"},
                      std::vector<std::string>{"compare"}, std::vector<std::string>{"bench"},
                      std::vector<std::string>{"bench", "io"}, std::vector<std::string>{"demo"}),
    [](const ::testing::TestParamInfo<std::vector<std::string>>& info) {
        std::string name;
        for (const auto& a : info.param) name += (name.empty() ? "" : "_") + a;
        return name;
    });

// Usage errors: exit 2, a message on stderr, nothing on stdout.
struct UsageErrorCase {
    const char* name;
    std::vector<std::string> args;
    const char* message;  // expected in stderr
};

class UsageError : public CliTest, public ::testing::WithParamInterface<UsageErrorCase> {};

TEST_P(UsageError, ExitsTwoWithAMessage) {
    auto r = imgtool(GetParam().args);
    EXPECT_EQ(r.exit_code, 2) << r;
    EXPECT_THAT(r.err, HasSubstr(GetParam().message)) << r;
    EXPECT_THAT(r.err, HasSubstr("--help")) << "points at the help" << r;
    EXPECT_EQ(r.out, "") << r;
}

INSTANTIATE_TEST_SUITE_P(
    All, UsageError,
    ::testing::Values(
        UsageErrorCase{"NoSubcommand", {}, "subcommand"},
        // CLI11 reports a missing subcommand before unexpected arguments, so these two only
        // say "A subcommand is required".
        UsageErrorCase{"UnknownSubcommand", {"frobnicate"}, ""},
        UsageErrorCase{"UnknownTopLevelOption", {"--bogus"}, ""},
        UsageErrorCase{"UnknownInfoOption", {"info", "--bogus", "x.png"}, "--bogus"},
        UsageErrorCase{"InfoWithoutFile", {"info"}, "FILE"},
        UsageErrorCase{"ConvertWithoutOutput", {"convert", "in.png"}, "OUT"},
        UsageErrorCase{"ConvertBadType", {"convert", "a.png", "b.png", "--type", "int7"}, "int7"},
        UsageErrorCase{"ConvertQualityOutOfRange",
                       {"convert", "a.png", "b.jpg", "--quality", "101"},
                       "101"},
        UsageErrorCase{"CompareWithOneFile", {"compare", "a.png"}, "B"},
        UsageErrorCase{"CompareBadMetric", {"compare", "a.png", "b.png", "--metric", "foo"},
                       "foo"},
        UsageErrorCase{"BenchWithoutArea", {"bench"}, "subcommand"},
        UsageErrorCase{"BenchIoWithoutInputs", {"bench", "io"}, "DIR_OR_FILES"},
        UsageErrorCase{"BenchIoTooFewRuns", {"bench", "io", "x.png", "--runs", "2"}, "2"},
        UsageErrorCase{"DemoUnexpectedArgument", {"demo", "extra"}, "extra"}),
    [](const ::testing::TestParamInfo<UsageErrorCase>& info) { return info.param.name; });

// ---------------------------------------------------------------------------------------------
// imgtool info

class Info : public CliTest {};

TEST_F(Info, TextDescribesKodim01) {
    auto r = imgtool({"info", kodim01()});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, StartsWith(kodim01() + "\n")) << r;
    EXPECT_THAT(r.out, HasSubstr("768 x 512")) << r;
    EXPECT_THAT(r.out, HasSubstr("3 (rgb)")) << r;
    EXPECT_THAT(r.out, HasSubstr("uint8")) << r;
    EXPECT_THAT(r.out, HasSubstr("png")) << r;
    EXPECT_THAT(r.out, HasSubstr(std::to_string(fs::file_size(kodim01())) + " bytes")) << r;
    EXPECT_EQ(r.err, "") << r;
}

TEST_F(Info, JsonDescribesKodim01) {
    auto r = imgtool({"info", kodim01(), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    auto j = parse_json(r);
    ASSERT_TRUE(j.is_array()) << r;
    ASSERT_EQ(j.size(), 1u) << r;
    const auto& i = j[0];
    EXPECT_EQ(i.value("path", ""), kodim01());
    EXPECT_EQ(i.value("width", 0), 768);
    EXPECT_EQ(i.value("height", 0), 512);
    EXPECT_EQ(i.value("channels", 0), 3);
    EXPECT_EQ(i.value("layout", ""), "rgb");
    EXPECT_EQ(i.value("sample_type", ""), "uint8");
    EXPECT_EQ(i.value("format", ""), "png");
    EXPECT_EQ(i.value("file_bytes", std::uint64_t{0}), fs::file_size(kodim01()));
    EXPECT_EQ(i.value("subimages", 0), 1);
}

TEST_F(Info, SeveralFilesAtOnce) {
    const std::string k05 = repo_path("data/images/kodim05.png");
    auto text = imgtool({"info", kodim01(), kodim03(), k05});
    ASSERT_EQ(text.exit_code, 0) << text;
    const auto p1 = text.out.find(kodim01() + "\n");
    const auto p3 = text.out.find(kodim03() + "\n");
    const auto p5 = text.out.find(k05 + "\n");
    ASSERT_NE(p1, std::string::npos) << text;
    ASSERT_NE(p3, std::string::npos) << text;
    ASSERT_NE(p5, std::string::npos) << text;
    EXPECT_LT(p1, p3) << "in argument order" << text;
    EXPECT_LT(p3, p5) << "in argument order" << text;

    auto json = imgtool({"info", kodim01(), kodim03(), k05, "--json"});
    ASSERT_EQ(json.exit_code, 0) << json;
    auto j = parse_json(json);
    ASSERT_TRUE(j.is_array() && j.size() == 3) << json;
    EXPECT_EQ(j[0].value("path", ""), kodim01());
    EXPECT_EQ(j[1].value("path", ""), kodim03());
    EXPECT_EQ(j[2].value("path", ""), k05);
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(j[k].value("file_bytes", std::uint64_t{0}),
                  fs::file_size(j[k].value("path", "")));
    }
}

TEST_F(Info, MissingFileFailsWithOneLineNamingIt) {
    const std::string missing = path("no-such-image.png");
    auto r = imgtool({"info", missing});
    EXPECT_EQ(r.exit_code, 1) << r;
    ASSERT_EQ(r.err_lines().size(), 1u) << r;
    EXPECT_THAT(r.err_lines()[0], HasSubstr(missing)) << r;
    EXPECT_THAT(r.err_lines()[0], StartsWith("imgtool: error: ")) << r;
    EXPECT_EQ(r.out, "") << r;
}

TEST_F(Info, GarbageFileFailsNamingIt) {
    std::mt19937 rng(12345);
    std::string garbage(4096, '\0');
    for (char& c : garbage) c = char(rng() & 0xff);
    const std::string file = path("garbage.png");
    write_bytes(file, garbage);
    auto r = imgtool({"info", file});
    EXPECT_EQ(r.exit_code, 1) << r;
    ASSERT_EQ(r.err_lines().size(), 1u) << r;
    EXPECT_THAT(r.err, HasSubstr(file)) << r;
    EXPECT_EQ(r.out, "") << r;
}

TEST_F(Info, EmptyFileFails) {
    const std::string file = path("empty.png");
    write_bytes(file, "");
    auto r = imgtool({"info", file});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr(file)) << r;
}

TEST_F(Info, FolderFails) {
    auto r = imgtool({"info", scratch().string()});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr(scratch().string())) << r;
}

TEST_F(Info, OneBadFileAmongGoodOnesStillDescribesTheOthers) {
    const std::string missing = path("missing.png");
    auto text = imgtool({"info", kodim01(), missing, kodim03()});
    EXPECT_EQ(text.exit_code, 1) << text;
    EXPECT_THAT(text.out, HasSubstr(kodim01())) << text;
    EXPECT_THAT(text.out, HasSubstr(kodim03())) << text;
    EXPECT_THAT(text.out, Not(HasSubstr(missing))) << text;
    ASSERT_EQ(text.err_lines().size(), 1u) << text;
    EXPECT_THAT(text.err, HasSubstr(missing)) << text;

    auto json = imgtool({"info", missing, kodim01(), "--json"});
    EXPECT_EQ(json.exit_code, 1) << json;
    auto j = parse_json(json);
    ASSERT_TRUE(j.is_array() && j.size() == 2) << json;
    EXPECT_EQ(j[0].value("path", ""), missing);
    ASSERT_TRUE(j[0].contains("error")) << json;
    EXPECT_EQ(j[0]["error"].value("kind", ""), "file-not-found");
    EXPECT_EQ(j[1].value("width", 0), 768);
    EXPECT_THAT(json.err, HasSubstr(missing)) << json;
}

TEST_F(Info, ReportsAlphaAndGray) {
    write_test_png(path("rgba.png"), 16, 8, 4);
    write_test_png(path("gray.png"), 16, 8, 1);
    auto r = imgtool({"info", path("rgba.png"), path("gray.png"), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = parse_json(r);
    ASSERT_TRUE(j.is_array() && j.size() == 2) << r;
    EXPECT_EQ(j[0].value("channels", 0), 4);
    EXPECT_EQ(j[0].value("layout", ""), "rgba");
    EXPECT_EQ(j[0].value("width", 0), 16);
    EXPECT_EQ(j[0].value("height", 0), 8);
    EXPECT_EQ(j[1].value("channels", 0), 1);
    EXPECT_EQ(j[1].value("layout", ""), "gray");
}

}  // namespace
}  // namespace imgtool::clitest
