// End-to-end tests of the CLI's format registry (apps/image_formats.hpp): the project's own
// formats (.itc, JPEG) everywhere a file is read, extensions choosing the writer, --codec
// contradictions, stdin probed by content, stdout with --format, verified writes under a file
// size limit, uncompressed headers that claim more than the file holds, and the lazy
// OpenImageIO module.
#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

class Formats : public CliTest {
protected:
    nlohmann::json info(const std::string& file) {
        auto r = imgtool({"info", file, "--json"});
        EXPECT_EQ(r.exit_code, 0) << r;
        auto j = parse_json(r);
        return j.is_array() && j.size() == 1 ? j[0] : nlohmann::json::object();
    }
    // compare --json of two files; mse (or -1 when it did not run).
    double mse(const std::string& a, const std::string& b) {
        auto r = imgtool({"compare", a, b, "--json"});
        EXPECT_EQ(r.exit_code, 0) << r;
        return parse_json(r).value("mse", -1.0);
    }
};

TEST_F(Formats, EncodeToJpgWritesJpegNotAContainer) {
    auto r = imgtool({"encode", kodim01(), path("k.jpg")});
    ASSERT_EQ(r.exit_code, 0) << r;
    const std::string bytes = read_bytes(path("k.jpg"));
    ASSERT_GE(bytes.size(), 3u);
    EXPECT_EQ(std::uint8_t(bytes[0]), 0xFF);
    EXPECT_EQ(std::uint8_t(bytes[1]), 0xD8);
    EXPECT_EQ(info(path("k.jpg")).value("format", ""), "jpeg");
}

TEST_F(Formats, CodecContradictingTheExtensionIsAnError) {
    auto a = imgtool({"encode", kodim01(), path("k.jpg"), "--codec", "lossless"});
    EXPECT_EQ(a.exit_code, 1) << a;
    EXPECT_THAT(a.err, HasSubstr(".itc")) << a;
    auto b = imgtool({"encode", kodim01(), path("k.itc"), "--codec", "jpeg"});
    EXPECT_EQ(b.exit_code, 1) << b;
    auto c = imgtool({"convert", kodim01(), path("k.png"), "--codec", "jpeg"});
    EXPECT_EQ(c.exit_code, 1) << c;
    EXPECT_THAT(c.err, HasSubstr("JPEG")) << c;
    auto d = imgtool({"encode", kodim01(), path("k.png")});
    EXPECT_EQ(d.exit_code, 1) << d;
    EXPECT_THAT(d.err, HasSubstr("convert")) << d;
    EXPECT_FALSE(fs::exists(path("k.jpg")));
    EXPECT_FALSE(fs::exists(path("k.itc")));
    EXPECT_FALSE(fs::exists(path("k.png")));
}

TEST_F(Formats, ContainerIsReadByInfoConvertAndCompare) {
    ASSERT_EQ(imgtool({"encode", kodim01(), path("k.itc")}).exit_code, 0);
    auto j = info(path("k.itc"));
    EXPECT_EQ(j.value("format", ""), "itc");
    EXPECT_EQ(j.value("width", 0), 768);
    EXPECT_EQ(j.value("height", 0), 512);
    auto c = imgtool({"convert", path("k.itc"), path("k.png")});
    ASSERT_EQ(c.exit_code, 0) << c;
    EXPECT_EQ(mse(path("k.png"), kodim01()), 0.0);
    EXPECT_EQ(mse(path("k.itc"), kodim01()), 0.0);
}

TEST_F(Formats, SequenceFramesAreReadAsImages) {
    std::vector<std::string> args = {"seq", "encode"};
    for (int i = 1; i <= 3; ++i) {
        char name[64];
        std::snprintf(name, sizeof name, "data/sequence/frame%02d.png", i);
        args.push_back(repo_path(name));
    }
    args.insert(args.end(), {"-o", path("s.itc")});
    auto e = imgtool(args);
    ASSERT_EQ(e.exit_code, 0) << e;
    auto j = info(path("s.itc"));
    EXPECT_EQ(j.value("format", ""), "itc-sequence");
    EXPECT_EQ(j.value("frames", 0), 3);
    ASSERT_EQ(imgtool({"convert", path("s.itc"), path("f0.png")}).exit_code, 0);
    EXPECT_EQ(mse(path("f0.png"), repo_path("data/sequence/frame01.png")), 0.0);
}

TEST_F(Formats, StdinIsProbedByContent) {
    // PNG on stdin (not taken as PNM any more).
    auto png = shell("cat " + shell_quote(kodim01()) + " | \"$IMGTOOL\" convert - " +
                     shell_quote(path("a.png")));
    ASSERT_EQ(png.exit_code, 0) << png;
    EXPECT_EQ(mse(path("a.png"), kodim01()), 0.0);
    // JPEG, .itc and EXR on stdin.
    ASSERT_EQ(imgtool({"encode", kodim01(), path("k.jpg")}).exit_code, 0);
    ASSERT_EQ(imgtool({"encode", kodim01(), path("k.itc")}).exit_code, 0);
    ASSERT_EQ(imgtool({"convert", kodim01(), path("k.exr"), "--type", "float"}).exit_code, 0);
    for (const char* f : {"k.jpg", "k.itc", "k.exr"}) {
        auto r = imgtool({"info", "-", "--json"}, path(f));
        EXPECT_EQ(r.exit_code, 0) << f << r;
        auto j = parse_json(r);
        EXPECT_EQ(j.is_array() ? j[0].value("width", 0) : 0, 768) << f;
    }
}

TEST_F(Formats, StdoutTakesFormat) {
    auto r = shell("\"$IMGTOOL\" convert " + shell_quote(kodim01()) + " - --format png > " +
                   shell_quote(path("o.png")));
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(read_bytes(path("o.png")).substr(1, 3), "PNG");
    EXPECT_EQ(mse(path("o.png"), kodim01()), 0.0);
    auto j = shell("\"$IMGTOOL\" convert " + shell_quote(kodim01()) + " - --format jpeg > " +
                   shell_quote(path("o.jpg")));
    ASSERT_EQ(j.exit_code, 0) << j;
    EXPECT_EQ(info(path("o.jpg")).value("format", ""), "jpeg");
}

TEST_F(Formats, RenderToStdout) {
    auto r = shell("\"$IMGTOOL\" render " + shell_quote(repo_path("data/scenes/whitted.json")) +
                   " --width 32 --height 24 -o - --format png > " + shell_quote(path("r.png")));
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = info(path("r.png"));
    EXPECT_EQ(j.value("width", 0), 32);
    EXPECT_EQ(j.value("format", ""), "png");
}

TEST_F(Formats, JpegDecoderOwnAndOiioAgreeClosely) {
    ASSERT_EQ(imgtool({"encode", kodim01(), path("k.jpg"), "--quality", "90"}).exit_code, 0);
    ASSERT_EQ(imgtool({"convert", path("k.jpg"), path("own.png")}).exit_code, 0);
    ASSERT_EQ(imgtool({"convert", path("k.jpg"), path("oiio.png"), "--decoder", "oiio"}).exit_code, 0);
    // Both are the accurate integer IDCT with fancy upsampling (libjpeg-turbo's defaults).
    EXPECT_EQ(mse(path("own.png"), path("oiio.png")), 0.0);
}

// Every output format under a file size limit: exit 1, the old file intact, no temporary file.
TEST_F(Formats, EveryWriterFailsCleanlyUnderAFileSizeLimit) {
    ASSERT_EQ(imgtool({"convert", kodim01(), path("src.exr"), "--type", "float"}).exit_code, 0);
    const std::vector<std::string> outputs = {"out.png", "out.ppm", "out.jpg", "out.itc",
                                              "out.tif", "out.exr", "out.bmp", "out.tga"};
    for (const std::string& name : outputs) {
        const std::string old_content = "the old file " + name;
        write_bytes(path(name), old_content);
        const std::string src = name == "out.exr" ? path("src.exr") : kodim01();
        // ulimit -f counts 512-byte blocks: 100 blocks = 51 200 bytes, less than any output.
        auto r = shell("trap '' XFSZ; ulimit -f 100; \"$IMGTOOL\" convert " + shell_quote(src) +
                       " " + shell_quote(path(name)) + (name == "out.exr" ? "" : ""));
        EXPECT_EQ(r.exit_code, 1) << name << r;
        EXPECT_THAT(r.err, HasSubstr(name)) << r;
        EXPECT_EQ(read_bytes(path(name)), old_content) << name;
        EXPECT_THAT(leftover_temporaries(scratch()), IsEmpty()) << name;
    }
    // The render's own writers too.
    write_bytes(path("r.png"), "old render");
    auto r = shell("trap '' XFSZ; ulimit -f 20; \"$IMGTOOL\" render " +
                   shell_quote(repo_path("data/scenes/whitted.json")) + " --width 320 --height 240 -o " +
                   shell_quote(path("r.png")));
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_EQ(read_bytes(path("r.png")), "old render");
    EXPECT_THAT(leftover_temporaries(scratch()), IsEmpty());
}

TEST_F(Formats, PpmHeaderClaimingMoreThanTheFileIsRefusedBeforeAllocating) {
    write_bytes(path("big.ppm"), "P6\n20000 10000\n255\nabc");
    // The refusal comes from the header check (the message says what the header claims and
    // what the file holds), not from an allocation of 600 MB that later finds no pixels.
    auto r = imgtool({"convert", path("big.ppm"), path("o.png")});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("big.ppm")) << r;
    EXPECT_THAT(r.err, HasSubstr("truncated")) << r;
    EXPECT_FALSE(fs::exists(path("o.png")));
}

TEST_F(Formats, HelpListsTheFormatsRead) {
    for (const char* sub : {"info", "convert", "decode", "encode"}) {
        auto r = imgtool({sub, "--help"});
        EXPECT_EQ(r.exit_code, 0) << r;
        EXPECT_THAT(r.out, HasSubstr(".itc")) << sub;
        EXPECT_THAT(r.out, HasSubstr("JPEG")) << sub;
    }
}

// PNG, PNM, JPEG and .itc are coded without OpenImageIO; TIFF and EXR load the module and
// round-trip through it.
TEST_F(Formats, OpenImageIoModuleIsLoadedOnlyForItsFormats) {
    auto maps_oiio = [&](const std::vector<std::string>& args) {
        // LD_DEBUG=files logs every object the dynamic loader opens.
        std::string cmd = "LD_DEBUG=files \"$IMGTOOL\"";
        for (const std::string& a : args) cmd += " " + shell_quote(a);
        auto r = shell(cmd + " 2>&1 >/dev/null");
        EXPECT_EQ(r.exit_code, 0) << r;
        return r.out.find("libOpenImageIO.so") != std::string::npos;
    };
    EXPECT_FALSE(maps_oiio({"--version"}));
    EXPECT_FALSE(maps_oiio({"convert", kodim01(), path("a.ppm")}));
    EXPECT_FALSE(maps_oiio({"convert", path("a.ppm"), path("a.jpg")}));
    EXPECT_FALSE(maps_oiio({"convert", path("a.jpg"), path("b.png")}));
    EXPECT_FALSE(maps_oiio({"encode", path("b.png"), path("b.itc")}));
    EXPECT_TRUE(maps_oiio({"convert", kodim01(), path("a.tif")}));
    EXPECT_TRUE(maps_oiio({"convert", path("a.tif"), path("a.exr"), "--type", "float"}));
    EXPECT_EQ(mse(path("a.tif"), kodim01()), 0.0);
    ASSERT_EQ(imgtool({"convert", path("a.exr"), path("c.png")}).exit_code, 0);
    EXPECT_EQ(mse(path("c.png"), kodim01()), 0.0);
}

}  // namespace
}  // namespace imgtool::clitest
