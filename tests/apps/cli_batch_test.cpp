// End-to-end tests of the batch form of encode, convert and quantize (apps/cli.hpp):
// `IN... --out-dir DIR [--ext E] [--shard I/N]`. Shards 0/2 and 1/2 write disjoint outputs whose
// union is byte-identical to one run without --shard; folders expand sorted; a corrupt or
// missing input among good ones is reported by name, gives exit 1 and leaves the good outputs
// complete (and no file of its own); misuses of --shard/--out-dir/--ext are exit 2 before any
// work; the single IN OUT form keeps working.
#include <algorithm>
#include <set>

#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;

struct Command {
    const char* name;
    std::vector<std::string> options;  // besides the files, --out-dir and --shard
    const char* ext;                   // of the outputs
};

const Command kCommands[] = {
    {"encode", {}, "itc"},
    {"encode", {"--codec", "jpeg", "--quality", "80"}, "jpg"},
    {"convert", {"--ext", "ppm", "--channels", "rgb"}, "ppm"},
    {"convert", {"--format", "pnm", "--type", "uint16"}, "pnm"},
    {"quantize", {"--colors", "8", "--dither", "fs"}, "png"},
    {"quantize", {"--bits", "332", "--ext", "ppm"}, "ppm"},
};

class BatchCli : public CliTest {
protected:
    void SetUp() override {
        CliTest::SetUp();
        fs::create_directories(path("in"));
        // Four inputs of different shapes, RGB and grey (no alpha: JPEG and PNM store none).
        const int sizes[][3] = {{40, 24, 3}, {17, 33, 1}, {64, 8, 3}, {31, 29, 3}};
        for (int i = 0; i < 4; ++i) {
            inputs_.push_back(path("in/img" + std::to_string(i) + ".png"));
            write_test_png(inputs_.back(), sizes[i][0], sizes[i][1], sizes[i][2]);
        }
    }

    RunResult batch(const Command& c, const std::vector<std::string>& files, const std::string& dir,
                    const std::vector<std::string>& extra = {}) {
        std::vector<std::string> args = {c.name};
        args.insert(args.end(), files.begin(), files.end());
        args.insert(args.end(), c.options.begin(), c.options.end());
        args.push_back("--out-dir");
        args.push_back(path(dir));
        args.insert(args.end(), extra.begin(), extra.end());
        return imgtool(args);
    }

    // File names in a folder (empty when it does not exist).
    std::set<std::string> names(const std::string& dir) const {
        std::set<std::string> s;
        if (!fs::is_directory(path(dir))) return s;
        for (const auto& e : fs::directory_iterator(path(dir))) s.insert(e.path().filename().string());
        return s;
    }

    std::vector<std::string> inputs_;
};

TEST_F(BatchCli, TwoShardsAreDisjointAndTogetherByteIdenticalToOneRun) {
    for (const Command& c : kCommands) {
        SCOPED_TRACE(std::string(c.name) + " ." + c.ext);
        const std::string tag = std::string(c.name) + "_" + c.ext;
        auto all = batch(c, inputs_, tag + "_all", {"--json"});
        ASSERT_EQ(all.exit_code, 0) << all;
        const nlohmann::json ja = parse_json(all);
        ASSERT_TRUE(ja.is_array()) << all;
        ASSERT_EQ(ja.size(), 4u) << all;
        for (std::size_t k = 0; k < 4; ++k) {
            EXPECT_EQ(ja[k]["input"], inputs_[k]) << "command-line order";
            EXPECT_EQ(ja[k]["output"], path(tag + "_all/img" + std::to_string(k) + "." + c.ext));
        }
        std::set<std::string> want;
        for (int k = 0; k < 4; ++k) want.insert("img" + std::to_string(k) + "." + c.ext);
        EXPECT_EQ(names(tag + "_all"), want);

        std::set<std::string> seen;
        for (int i = 0; i < 2; ++i) {
            const std::string dir = tag + "_s" + std::to_string(i);
            auto r = batch(c, inputs_, dir, {"--shard", std::to_string(i) + "/2", "--json"});
            ASSERT_EQ(r.exit_code, 0) << r;
            const nlohmann::json j = parse_json(r);
            ASSERT_EQ(j.size(), 2u) << r;
            EXPECT_EQ(j[0]["input"], inputs_[std::size_t(i)]) << r;  // inputs k with k % 2 == i
            EXPECT_EQ(j[1]["input"], inputs_[std::size_t(i) + 2]) << r;
            for (const std::string& n : names(dir)) {
                EXPECT_TRUE(seen.insert(n).second) << n << " written by both shards";
                EXPECT_EQ(read_bytes(path(dir + "/" + n)), read_bytes(path(tag + "_all/" + n))) << n;
            }
        }
        EXPECT_EQ(seen, want) << "the shards together write every output";
    }
}

TEST_F(BatchCli, BatchOutputsEqualTheSingleForm) {
    auto b = batch(kCommands[4], {inputs_[1]}, "q");
    ASSERT_EQ(b.exit_code, 0) << b;
    EXPECT_THAT(b.out, HasSubstr(path("q/img1.png") + ": 8 colours")) << "the text line per input" << b;
    auto s = imgtool({"quantize", inputs_[1], path("single8.png"), "--colors", "8", "--dither", "fs"});
    ASSERT_EQ(s.exit_code, 0) << s;
    EXPECT_EQ(read_bytes(path("q/img1.png")), read_bytes(path("single8.png")));
    auto e = imgtool({"encode", inputs_[2], path("single.itc")});
    ASSERT_EQ(e.exit_code, 0) << e;
    auto eb = batch(kCommands[0], {inputs_[2]}, "e");
    ASSERT_EQ(eb.exit_code, 0) << eb;
    EXPECT_EQ(read_bytes(path("e/img2.itc")), read_bytes(path("single.itc")));
}

TEST_F(BatchCli, FoldersExpandSortedInTheirPlace) {
    fs::create_directories(path("more"));
    write_test_png(path("more/b.png"), 9, 9, 3);
    write_test_png(path("more/a.png"), 8, 8, 3);
    auto r = imgtool({"convert", inputs_[3], path("more"), inputs_[0], "--out-dir", path("out"), "--ext",
                      "ppm", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    const nlohmann::json j = parse_json(r);
    ASSERT_EQ(j.size(), 4u) << r;
    EXPECT_EQ(j[0]["input"], inputs_[3]);
    EXPECT_EQ(j[1]["input"], path("more/a.png"));
    EXPECT_EQ(j[2]["input"], path("more/b.png"));
    EXPECT_EQ(j[3]["input"], inputs_[0]);
    EXPECT_EQ(j[1]["width"], 8);
    EXPECT_EQ(j[1]["format"], "ppm");
    // Shard 1/3 of that list: k = 1 only.
    auto s = imgtool({"convert", inputs_[3], path("more"), inputs_[0], "--out-dir", path("sh"), "--ext",
                      "ppm", "--shard", "1/3"});
    ASSERT_EQ(s.exit_code, 0) << s;
    EXPECT_EQ(names("sh"), (std::set<std::string>{"a.ppm"}));
}

TEST_F(BatchCli, CorruptAndMissingInputsFailAloneAndTheOthersComplete) {
    // A PNG cut in the middle of its image data, and a file that does not exist.
    const std::string good = read_bytes(inputs_[0]);
    write_bytes(path("in/broken.png"), good.substr(0, good.size() / 2));
    for (const Command& c : {kCommands[0], kCommands[2], kCommands[4]}) {
        SCOPED_TRACE(c.name);
        const std::string dir = std::string(c.name) + "_out";
        auto r = batch(c, {inputs_[1], path("in/broken.png"), path("in/nothere.png"), inputs_[3]}, dir,
                       {"--json"});
        EXPECT_EQ(r.exit_code, 1) << r;
        EXPECT_THAT(r.err, HasSubstr("broken.png")) << r;
        EXPECT_THAT(r.err, HasSubstr("nothere.png")) << r;
        EXPECT_THAT(r.err, HasSubstr("2 of 4 inputs failed")) << r;
        const nlohmann::json j = parse_json(r);
        ASSERT_EQ(j.size(), 4u) << r;
        EXPECT_FALSE(j[0].contains("error"));
        EXPECT_TRUE(j[1].contains("error"));
        EXPECT_EQ(j[2]["error"]["kind"], "file-not-found") << r;
        EXPECT_FALSE(j[3].contains("error"));
        // The good outputs are there and the same as from a run of the good inputs alone.
        EXPECT_EQ(names(dir), (std::set<std::string>{std::string("img1.") + c.ext, std::string("img3.") + c.ext}));
        EXPECT_TRUE(leftover_temporaries(path(dir)).empty());
        auto ok = batch(c, {inputs_[1], inputs_[3]}, dir + "_ref");
        ASSERT_EQ(ok.exit_code, 0) << ok;
        for (const char* n : {"img1.", "img3."}) {
            const std::string f = std::string(n) + c.ext;
            EXPECT_EQ(read_bytes(path(dir + "/" + f)), read_bytes(path(dir + "_ref/" + f))) << f;
        }
    }
}

TEST_F(BatchCli, MisusesAreUsageErrorsBeforeAnyWork) {
    struct Case {
        std::vector<std::string> args;
        const char* message;
    };
    const std::string out = path("out");
    const std::vector<Case> cases = {
        {{"encode", inputs_[0], inputs_[1], "--out-dir", out, "--shard", "2/2"}, "--shard expects I/N"},
        {{"convert", inputs_[0], "--out-dir", out, "--ext", "ppm", "--shard", "x/2"}, "--shard expects I/N"},
        {{"quantize", inputs_[0], "--out-dir", out, "--shard", "1/0"}, "--shard expects I/N"},
        {{"quantize", inputs_[0], "--out-dir", out, "--shard", "-1/2"}, "--shard expects I/N"},
        {{"quantize", inputs_[0], "--out-dir", out, "--shard", "1"}, "--shard expects I/N"},
        {{"encode", inputs_[0], path("a.itc"), "--shard", "0/2"}, "--out-dir"},
        {{"convert", inputs_[0], path("a.ppm"), "--ext", "ppm"}, "--out-dir"},
        {{"convert", inputs_[0], inputs_[1], "--out-dir", out}, "--ext"},
        {{"convert", inputs_[0], inputs_[1], path("c.png")}, "--out-dir"},
        {{"encode", inputs_[0]}, "OUT"},
        {{"quantize", inputs_[0], inputs_[0], "--out-dir", out}, "would both write"},
        {{"quantize", inputs_[0], "--out-dir", path("in")}, "would replace its input"},
        {{"quantize", inputs_[0], "--out-dir", out, "--palette-out", path("p.png")}, "--palette-out"},
        {{"encode", "-", "--out-dir", out}, "stdin"},
        {{"encode", inputs_[0], "--out-dir", out, "--ext", "png"}, ""},  // exit 1 below, no folder
    };
    for (const Case& c : cases) {
        auto r = imgtool(c.args);
        if (*c.message == '\0') {  // not a usage error, but refused before the folder is made
            EXPECT_EQ(r.exit_code, 1) << r;
            EXPECT_THAT(r.err, HasSubstr("encode writes the .itc container or JPEG")) << r;
            continue;
        }
        EXPECT_EQ(r.exit_code, 2) << r;
        EXPECT_THAT(r.err, HasSubstr(c.message)) << r;
        EXPECT_THAT(r.err, HasSubstr("--help")) << r;
    }
    EXPECT_FALSE(fs::exists(out)) << "nothing was created";
    EXPECT_EQ(names("in").size(), 4u);
}

TEST_F(BatchCli, AShardWithoutInputsSucceedsEmpty) {
    auto r = batch(kCommands[0], {inputs_[0]}, "none", {"--shard", "1/2", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(parse_json(r), nlohmann::json::array()) << r;
    EXPECT_TRUE(names("none").empty());
}

TEST_F(BatchCli, HelpShowsTheBatchForm) {
    for (const char* cmd : {"encode", "convert", "quantize"}) {
        auto r = imgtool({cmd, "--help"});
        ASSERT_EQ(r.exit_code, 0) << r;
        EXPECT_THAT(r.out, HasSubstr("--out-dir")) << r;
        EXPECT_THAT(r.out, HasSubstr("--shard")) << r;
        EXPECT_THAT(r.out, HasSubstr("IN OUT")) << r;
        EXPECT_THAT(r.out, HasSubstr(std::string("imgtool ") + cmd + " ")) << r;
    }
}

}  // namespace
}  // namespace imgtool::clitest
