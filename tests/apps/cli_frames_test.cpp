// End-to-end tests of `imgtool render --frames A:B -o PATTERN` (animations): one file per frame,
// the same pictures as one `--frame N` run each, for both renderers; usage errors for a bad range
// or a pattern without its one %d, and nothing written when the range or the folder is wrong.
#include <cstdio>

#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;

class RenderFrames : public CliTest {
protected:
    std::string scene() { return repo_path("data/scenes/animation.json"); }
};

TEST_F(RenderFrames, OneFilePerFrameEqualToSingleFrameRuns) {
    for (const char* renderer : {"ray", "raster"}) {
        SCOPED_TRACE(renderer);
        const std::string pattern = path(std::string(renderer) + "_f%03d.png");
        auto r = imgtool({"render", scene(), "--renderer", renderer, "--frames", "4:6", "-o", pattern, "--width",
                          "40", "--height", "30", "--json"});
        ASSERT_EQ(r.exit_code, 0) << r;
        const nlohmann::json j = parse_json(r);
        ASSERT_EQ(j["frames"].size(), 3u);
        std::string previous;
        for (int f = 4; f <= 6; ++f) {
            const std::string file = path(std::string(renderer) + "_f00" + std::to_string(f) + ".png");
            EXPECT_EQ(j["frames"][f - 4]["output"], file);
            const std::string bytes = read_bytes(file);
            ASSERT_FALSE(bytes.empty());
            EXPECT_NE(bytes, previous);  // the scene moves between frames
            previous = bytes;
            // the same bytes as rendering that frame alone
            auto one = imgtool({"render", scene(), "--renderer", renderer, "--frame", std::to_string(f), "-o",
                                path("one.png"), "--width", "40", "--height", "30"});
            ASSERT_EQ(one.exit_code, 0) << one;
            EXPECT_EQ(read_bytes(path("one.png")), bytes) << "frame " << f;
        }
    }
    EXPECT_TRUE(leftover_temporaries(scratch()).empty());
}

TEST_F(RenderFrames, UsageErrorsAndNothingWritten) {
    struct Case {
        std::vector<std::string> args;
        int exit_code;
        const char* message;
    };
    const Case cases[] = {
        {{"--frames", "3:1", "-o", path("f%d.png")}, 2, "0 <= A <= B"},
        {{"--frames", "a:b", "-o", path("f%d.png")}, 2, "two integer frames"},
        {{"--frames", "1:2", "-o", path("f.png")}, 2, "exactly one %d"},
        {{"--frames", "1:2", "-o", path("f%d_%d.png")}, 2, "exactly one %d"},
        {{"--frames", "1:2", "-o", path("f%s.png")}, 2, "exactly one %d"},
        {{"--frames", "0:999", "-o", path("f%d.png")}, 1, "last frame 23"},
        {{"--frames", "0:1", "-o", path("missing/f%d.png")}, 1, "folder does not exist"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> args = {"render", scene(), "--width", "16", "--height", "12"};
        args.insert(args.end(), c.args.begin(), c.args.end());
        auto r = imgtool(args);
        EXPECT_EQ(r.exit_code, c.exit_code) << r;
        EXPECT_THAT(r.err, HasSubstr(c.message)) << r;
    }
    EXPECT_EQ(entry_count(scratch()), 1u) << "only the tmp folder";  // no frame was written
}

TEST_F(RenderFrames, ShardsTogetherWriteEveryFrameOnceWithTheSameBytes) {
    auto all = imgtool({"render", scene(), "--frames", "2:8", "-o", path("all_%02d.png"), "--width", "32",
                        "--height", "24"});
    ASSERT_EQ(all.exit_code, 0) << all;
    for (int i = 0; i < 3; ++i) {
        auto r = imgtool({"render", scene(), "--frames", "2:8", "--shard", std::to_string(i) + "/3", "-o",
                          path("sh_%02d.png"), "--width", "32", "--height", "24", "--json"});
        ASSERT_EQ(r.exit_code, 0) << r;
        const nlohmann::json j = parse_json(r);
        for (const auto& f : j["frames"]) EXPECT_EQ((f["frame"].get<int>() - 2) % 3, i);  // its own frames only
    }
    for (int f = 2; f <= 8; ++f) {
        char a[32], b[32];
        std::snprintf(a, sizeof a, "all_%02d.png", f);
        std::snprintf(b, sizeof b, "sh_%02d.png", f);
        EXPECT_EQ(read_bytes(path(b)), read_bytes(path(a))) << "frame " << f;
    }
    for (const char* bad : {"3/3", "-1/2", "1/0", "1-2", "x/2"}) {
        auto r = imgtool({"render", scene(), "--frames", "2:8", "--shard", bad, "-o", path("x%d.png")});
        EXPECT_EQ(r.exit_code, 2) << r;
        EXPECT_THAT(r.err, HasSubstr("--shard expects I/N")) << r;
    }
    auto no_frames = imgtool({"render", scene(), "--shard", "0/2", "-o", path("x.png")});
    EXPECT_EQ(no_frames.exit_code, 2) << no_frames;
}

// The documented way to spread frames over cores or ssh hosts: GNU parallel runs the shards
// (scripts/render_shards_parallel.sh), then the frames are joined into one sequence file; the
// result is byte-identical to rendering and joining on one machine.
TEST_F(RenderFrames, GnuParallelShardsJoinToTheSameSequenceAsOneRun) {
    if (run({"/bin/sh", "-c", "command -v parallel"}).exit_code != 0) GTEST_SKIP() << "GNU parallel not installed";
    const std::string script = repo_path("scripts/render_shards_parallel.sh");
    auto r = shell("bash " + shell_quote(script) + " " + shell_quote(scene()) + " 0:5 2 " + shell_quote(path("par")) +
                   " -j 2");
    ASSERT_EQ(r.exit_code, 0) << r;
    fs::create_directory(path("one"));
    auto one = imgtool({"render", scene(), "--frames", "0:5", "-o", path("one/frame%04d.png")});
    ASSERT_EQ(one.exit_code, 0) << one;
    for (int f = 0; f <= 5; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "/frame%04d.png", f);
        EXPECT_EQ(read_bytes(path("par") + name), read_bytes(path("one") + name)) << f;
    }
    std::vector<std::string> args = {"seq", "encode"};
    for (int f = 0; f <= 5; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "/frame%04d.png", f);
        args.push_back(path("one") + name);
    }
    args.insert(args.end(), {"-o", path("one.itc")});
    auto joined = imgtool(args);
    ASSERT_EQ(joined.exit_code, 0) << joined;
    const std::string seq = read_bytes(path("par/animation.itc"));
    EXPECT_FALSE(seq.empty());
    EXPECT_EQ(seq, read_bytes(path("one.itc")));
}

}  // namespace
}  // namespace imgtool::clitest
