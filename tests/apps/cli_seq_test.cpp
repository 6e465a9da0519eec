// End-to-end tests of `imgtool seq encode` / `seq decode`: lossless round trip of the shipped
// frames, random access with --frame, the closed-loop bound and open-loop drift in --json, and
// refusals (damaged files, bad patterns, mismatched frames) that write no frames.
#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

class Seq : public CliTest {
protected:
    // The first n shipped frames, as paths.
    std::vector<std::string> frames(int n) const {
        std::vector<std::string> f;
        for (int i = 1; i <= n; ++i) {
            char name[64];
            std::snprintf(name, sizeof name, "data/sequence/frame%02d.png", i);
            f.push_back(repo_path(name));
        }
        return f;
    }
    RunResult encode(int n, std::vector<std::string> extra) {
        std::vector<std::string> args{"seq", "encode"};
        for (const auto& f : frames(n)) args.push_back(f);
        args.insert(args.end(), {"-o", path("s.itc")});
        args.insert(args.end(), extra.begin(), extra.end());
        return imgtool(args);
    }
};

TEST_F(Seq, LosslessRoundTripOfTheShippedFrames) {
    auto r = encode(6, {"--keyframe-interval", "4"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, HasSubstr("bits/pixel")) << r;
    auto d = imgtool({"seq", "decode", path("s.itc"), "-o", path("out/f%02d.png")});
    ASSERT_NE(d.exit_code, 0) << "the output folder does not exist yet" << d;
    fs::create_directories(path("out"));
    d = imgtool({"seq", "decode", path("s.itc"), "-o", path("out/f%02d.png")});
    ASSERT_EQ(d.exit_code, 0) << d;
    const auto src = frames(6);
    for (int i = 0; i < 6; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "out/f%02d.png", i);
        EXPECT_TRUE(same_decoded_pixels(src[std::size_t(i)], path(name))) << i;
    }
    EXPECT_THAT(leftover_temporaries(path("out")), IsEmpty());
}

TEST_F(Seq, RandomAccessDecodesOneFrame) {
    ASSERT_EQ(encode(7, {"--keyframe-interval", "3", "--lossy", "--step", "6"}).exit_code, 0);
    auto d = imgtool({"seq", "decode", path("s.itc"), "-o", path("one%d.png"), "--frame", "5"});
    ASSERT_EQ(d.exit_code, 0) << d;
    EXPECT_TRUE(fs::exists(path("one5.png")));
    EXPECT_EQ(entry_count(scratch()), 3u) << "s.itc, one5.png and the tmp folder only";
    auto bad = imgtool({"seq", "decode", path("s.itc"), "-o", path("x%d.png"), "--frame", "7"});
    EXPECT_EQ(bad.exit_code, 1) << bad;
    EXPECT_THAT(bad.err, HasSubstr("does not exist")) << bad;
}

TEST_F(Seq, JsonShowsTheClosedLoopBoundAndTheOpenLoopDrift) {
    auto closed = encode(10, {"--keyframe-interval", "16", "--lossy", "--step", "8", "--json"});
    ASSERT_EQ(closed.exit_code, 0) << closed;
    const auto c = parse_json(closed);
    EXPECT_EQ(c.value("mode", ""), "closed-loop");
    for (const auto& f : c["frames"]) EXPECT_LE(f.value("max_abs_error", 99.0), 4.0);
    auto open = encode(10, {"--keyframe-interval", "16", "--lossy", "--step", "8", "--open-loop",
                            "--json"});
    ASSERT_EQ(open.exit_code, 0) << open;
    const auto o = parse_json(open);
    EXPECT_EQ(o.value("mode", ""), "open-loop");
    EXPECT_GT(o["frames"][9].value("max_abs_error", 0.0), 12.0) << "errors add up";
}

TEST_F(Seq, DamagedFilesAndBadPatternsWriteNoFrames) {
    ASSERT_EQ(encode(4, {}).exit_code, 0);
    std::string bytes = read_bytes(path("s.itc"));
    bytes[bytes.size() / 2] ^= 0x10;
    write_bytes(path("bad.itc"), bytes);
    auto r = imgtool({"seq", "decode", path("bad.itc"), "-o", path("f%d.png")});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("bad.itc")) << r;
    EXPECT_THAT(r.err, HasSubstr("CRC")) << r;
    EXPECT_FALSE(fs::exists(path("f0.png")));
    auto p = imgtool({"seq", "decode", path("s.itc"), "-o", path("nofield.png")});
    EXPECT_EQ(p.exit_code, 1) << p;
    EXPECT_FALSE(fs::exists(path("nofield.png")));
    auto mixed = imgtool({"seq", "encode", repo_path("data/sequence/frame01.png"),
                          repo_path("data/images/kodim03.png"), "-o", path("m.itc")});
    EXPECT_EQ(mixed.exit_code, 1) << mixed;
    EXPECT_FALSE(fs::exists(path("m.itc")));
}

TEST_F(Seq, HelpHasExamples) {
    for (auto args : {std::vector<std::string>{"seq", "--help"},
                      std::vector<std::string>{"seq", "encode", "--help"},
                      std::vector<std::string>{"seq", "decode", "--help"}}) {
        auto r = imgtool(args);
        EXPECT_EQ(r.exit_code, 0) << r;
        EXPECT_THAT(r.out, HasSubstr("Examples")) << r;
    }
}

}  // namespace
}  // namespace imgtool::clitest
