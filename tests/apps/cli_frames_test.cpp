// End-to-end tests of `imgtool render --frames A:B -o PATTERN` (animations): one file per frame,
// the same pictures as one `--frame N` run each, for both renderers; usage errors for a bad range
// or a pattern without its one %d, and nothing written when the range or the folder is wrong.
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

}  // namespace
}  // namespace imgtool::clitest
