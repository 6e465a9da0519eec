// End-to-end tests of `imgtool convert`: lossless round trips through every lossless format,
// type and layout changes, refusals, atomic replacement, and PNM on stdin / stdout.
#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;

class Convert : public CliTest {
protected:
    void SetUp() override {
        CliTest::SetUp();
        out_dir_ = scratch() / "out";
        fs::create_directories(out_dir_);
    }
    // A path in the output folder (which must hold no temporary files afterwards).
    std::string out(const std::string& name) const { return (out_dir_ / name).string(); }
    const fs::path& out_dir() const { return out_dir_; }

    nlohmann::json info_json(const std::string& file) {
        auto r = imgtool({"info", file, "--json"});
        EXPECT_EQ(r.exit_code, 0) << r;
        auto j = parse_json(r);
        if (!j.is_array() || j.size() != 1) {
            ADD_FAILURE() << "info --json gave no single object" << r;
            return nlohmann::json::object();
        }
        return j[0];
    }

    // Asserts that `imgtool compare --json` calls the files identical.
    void expect_identical_by_compare(const std::string& a, const std::string& b) {
        auto r = imgtool({"compare", a, b, "--json"});
        ASSERT_EQ(r.exit_code, 0) << r;
        auto j = parse_json(r);
        EXPECT_EQ(j.value("mse", -1.0), 0.0) << r;
        EXPECT_EQ(j.value("psnr_db", nlohmann::json()), "inf") << r;
        EXPECT_EQ(j.value("max_abs_error", -1.0), 0.0) << r;
    }

    void expect_no_temporaries() {
        EXPECT_THAT(leftover_temporaries(out_dir_), IsEmpty());
        EXPECT_THAT(leftover_temporaries(tmpdir()), IsEmpty());
    }

private:
    fs::path out_dir_;
};

TEST_F(Convert, PngToFloatExrAndBackIsBitExact) {
    auto to_exr = imgtool({"convert", kodim01(), out("k.exr"), "--type", "float"});
    ASSERT_EQ(to_exr.exit_code, 0) << to_exr;
    EXPECT_EQ(to_exr.out, "") << to_exr;
    const ImageInfo exr = probe(out("k.exr"));
    EXPECT_EQ(exr.format, "openexr");
    EXPECT_EQ(exr.type, SampleType::float32);
    EXPECT_EQ(exr.width, 768);
    EXPECT_EQ(exr.height, 512);

    auto to_png = imgtool({"convert", out("k.exr"), out("k.png"), "--type", "uint8"});
    ASSERT_EQ(to_png.exit_code, 0) << to_png;
    EXPECT_EQ(probe(out("k.png")).format, "png");
    EXPECT_EQ(probe(out("k.png")).type, SampleType::uint8);

    expect_identical_by_compare(kodim01(), out("k.png"));
    EXPECT_TRUE(same_decoded_pixels(kodim01(), out("k.png")));
    expect_no_temporaries();
}

// PNG -> each lossless 8-bit format: the same samples come back.
class ConvertLossless : public Convert, public ::testing::WithParamInterface<const char*> {};

TEST_P(ConvertLossless, IsBitExact) {
    const std::string file = out(std::string("k.") + GetParam());
    auto r = imgtool({"convert", kodim01(), file});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.out, "") << r;
    EXPECT_EQ(r.err, "") << r;
    ASSERT_TRUE(fs::exists(file));
    EXPECT_TRUE(same_decoded_pixels(kodim01(), file));
    expect_no_temporaries();
}

INSTANTIATE_TEST_SUITE_P(Formats, ConvertLossless,
                         ::testing::Values("ppm", "tif", "bmp"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                             return std::string(info.param);
                         });

TEST_F(Convert, Uint16PngRoundTripIsBitExact) {
    auto up = imgtool({"convert", kodim01(), out("k16.png"), "--type", "uint16"});
    ASSERT_EQ(up.exit_code, 0) << up;
    EXPECT_EQ(probe(out("k16.png")).type, SampleType::uint16);
    auto down = imgtool({"convert", out("k16.png"), out("k8.png"), "--type", "uint8"});
    ASSERT_EQ(down.exit_code, 0) << down;
    EXPECT_TRUE(same_decoded_pixels(kodim01(), out("k8.png")));
}

TEST_F(Convert, ChannelsGrayGivesOneChannel) {
    auto r = imgtool({"convert", kodim01(), out("gray.png"), "--channels", "gray"});
    ASSERT_EQ(r.exit_code, 0) << r;
    auto j = info_json(out("gray.png"));
    EXPECT_EQ(j.value("channels", 0), 1);
    EXPECT_EQ(j.value("layout", ""), "gray");
    EXPECT_EQ(j.value("width", 0), 768);
    EXPECT_EQ(j.value("height", 0), 512);

    auto pgm = imgtool({"convert", kodim01(), out("gray.pgm"), "--channels", "gray"});
    ASSERT_EQ(pgm.exit_code, 0) << pgm;
    EXPECT_EQ(read_bytes(out("gray.pgm")).substr(0, 2), "P5");
    EXPECT_TRUE(same_decoded_pixels(out("gray.png"), out("gray.pgm")));
}

TEST_F(Convert, AddingAndDroppingAlpha) {
    auto add = imgtool({"convert", kodim01(), out("rgba.png"), "--channels", "rgba"});
    ASSERT_EQ(add.exit_code, 0) << add;
    EXPECT_EQ(probe(out("rgba.png")).channels, 4);
    auto drop = imgtool({"convert", out("rgba.png"), out("rgb.png"), "--channels", "rgb"});
    ASSERT_EQ(drop.exit_code, 0) << drop;
    EXPECT_TRUE(same_decoded_pixels(kodim01(), out("rgb.png")));
}

TEST_F(Convert, FloatToPngWarnsAndStoresUint16) {
    auto r = imgtool({"convert", kodim01(), out("f.png"), "--type", "float"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.err, HasSubstr("imgtool: warning: ")) << r;
    EXPECT_THAT(r.err, HasSubstr("uint16")) << r;
    EXPECT_EQ(probe(out("f.png")).type, SampleType::uint16);
}

TEST_F(Convert, RgbaToJpegWithoutChannelsIsRefused) {
    write_test_png(path("rgba.png"), 32, 16, 4);
    const std::string jpg = out("rgba.jpg");
    auto r = imgtool({"convert", path("rgba.png"), jpg});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("alpha")) << r;
    EXPECT_THAT(r.err, HasSubstr(jpg)) << r;
    EXPECT_FALSE(fs::exists(jpg));
    EXPECT_EQ(entry_count(out_dir()), 0u) << "nothing at all is left in the output folder";

    // With the alpha dropped it works.
    auto ok = imgtool({"convert", path("rgba.png"), jpg, "--channels", "rgb"});
    EXPECT_EQ(ok.exit_code, 0) << ok;
    EXPECT_EQ(probe(jpg).format, "jpeg");
    expect_no_temporaries();
}

TEST_F(Convert, MissingInputCreatesNoOutput) {
    const std::string missing = path("missing.png");
    auto r = imgtool({"convert", missing, out("x.png")});
    EXPECT_EQ(r.exit_code, 1) << r;
    ASSERT_EQ(r.err_lines().size(), 1u) << r;
    EXPECT_THAT(r.err, HasSubstr(missing)) << r;
    EXPECT_EQ(r.out, "") << r;
    EXPECT_EQ(entry_count(out_dir()), 0u);
}

TEST_F(Convert, GarbageInputCreatesNoOutput) {
    write_bytes(path("garbage.png"), std::string(2000, '\x5a'));
    auto r = imgtool({"convert", path("garbage.png"), out("x.png")});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr(path("garbage.png"))) << r;
    EXPECT_EQ(entry_count(out_dir()), 0u);
}

// A PNG cut in the middle of its pixel data: the header still reads, the pixels do not.
TEST_F(Convert, TruncatedInputFailsAndCreatesNoOutput) {
    write_bytes(path("cut.png"), read_bytes(kodim01()).substr(0, 300000));
    auto r = imgtool({"convert", path("cut.png"), out("x.png")});
    EXPECT_EQ(r.exit_code, 1) << r;
    ASSERT_FALSE(r.err_lines().empty()) << r;
    // (libpng itself prints a "libpng error: ..." line before imgtool's own.)
    EXPECT_THAT(r.err_lines().back(), StartsWith("imgtool: error: " + path("cut.png"))) << r;
    EXPECT_EQ(entry_count(out_dir()), 0u);
}

TEST_F(Convert, UnknownOutputExtensionFailsCleanly) {
    auto r = imgtool({"convert", kodim01(), out("x.nosuchformat")});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr(out("x.nosuchformat"))) << r;
    EXPECT_EQ(entry_count(out_dir()), 0u);
}

TEST_F(Convert, OutputInMissingFolderFails) {
    const std::string target = out("no/such/folder/x.png");
    auto r = imgtool({"convert", kodim01(), target});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr(target)) << r;
    EXPECT_FALSE(fs::exists(out("no")));
}

// A failed convert over an existing file leaves it byte for byte as it was, whatever the
// stage the failure happens at.
TEST_F(Convert, FailureLeavesAnExistingOutputUntouched) {
    write_test_png(path("rgba.png"), 32, 16, 4);
    const std::string jpg = out("photo.jpg");
    save_as(kodim03(), jpg, 0, 80);
    const std::string before = read_bytes(jpg);
    ASSERT_FALSE(before.empty());

    auto refused = imgtool({"convert", path("rgba.png"), jpg});  // alpha into JPEG
    EXPECT_EQ(refused.exit_code, 1) << refused;
    EXPECT_EQ(read_bytes(jpg), before) << "refused write replaced the file";

    auto missing = imgtool({"convert", path("missing.png"), jpg});
    EXPECT_EQ(missing.exit_code, 1) << missing;
    EXPECT_EQ(read_bytes(jpg), before) << "failed read replaced the file";

    write_bytes(path("garbage.png"), std::string(3000, '\x01'));
    auto garbage = imgtool({"convert", path("garbage.png"), jpg});
    EXPECT_EQ(garbage.exit_code, 1) << garbage;
    EXPECT_EQ(read_bytes(jpg), before) << "failed decode replaced the file";

    EXPECT_EQ(entry_count(out_dir()), 1u);
    expect_no_temporaries();
}

// The last stage failing: encoding succeeds but the rename onto the target cannot happen
// (the target is a folder). The temporary file must be gone and the folder intact.
TEST_F(Convert, FailedRenameLeavesNoTemporaryFile) {
    fs::create_directories(out("taken.png"));
    write_bytes(out("taken.png/keep.txt"), "keep");
    auto r = imgtool({"convert", kodim03(), out("taken.png")});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr(out("taken.png"))) << r;
    EXPECT_TRUE(fs::is_directory(out("taken.png")));
    EXPECT_EQ(read_bytes(out("taken.png/keep.txt")), "keep");
    EXPECT_EQ(entry_count(out_dir()), 1u);
    expect_no_temporaries();
}

TEST_F(Convert, SuccessReplacesAnExistingFileAndLeavesNoTemporary) {
    write_bytes(out("k.png"), "old contents");
    auto r = imgtool({"convert", kodim03(), out("k.png")});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_TRUE(same_decoded_pixels(kodim03(), out("k.png")));
    EXPECT_EQ(entry_count(out_dir()), 1u);
    expect_no_temporaries();
    // A new file gets ordinary permissions, not mkstemp's 0600.
    const auto perms = fs::status(out("k.png")).permissions();
    EXPECT_NE(perms & fs::perms::owner_read, fs::perms::none);
    EXPECT_NE(perms & fs::perms::owner_write, fs::perms::none);
}

TEST_F(Convert, DashWritesPnmToStdout) {
    auto r = imgtool({"convert", kodim01(), "-"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    ASSERT_THAT(r.out, StartsWith("P6")) << r;
    EXPECT_THAT(r.out, StartsWith("P6\n768 512\n255\n")) << r;
    EXPECT_GE(r.out.size(), std::size_t(768) * 512 * 3);
    EXPECT_LT(r.out.size(), std::size_t(768) * 512 * 3 + 64);
    // The bytes are the image.
    write_bytes(path("stdout.ppm"), r.out);
    EXPECT_TRUE(same_decoded_pixels(kodim01(), path("stdout.ppm")));
    EXPECT_THAT(leftover_temporaries(tmpdir()), IsEmpty());
    EXPECT_THAT(leftover_temporaries(scratch()), IsEmpty());
}

TEST_F(Convert, DashWritesPgmForGray) {
    auto r = imgtool({"convert", kodim01(), "-", "--channels", "gray"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, StartsWith("P5")) << r;
}

TEST_F(Convert, DashReadsPnmFromStdin) {
    save_as(kodim01(), path("k.ppm"));
    auto r = imgtool({"convert", "-", out("k.png")}, path("k.ppm"));
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_TRUE(same_decoded_pixels(kodim01(), out("k.png")));
}

TEST_F(Convert, PipeIntoInfo) {
    const std::string pipe = "\"$IMGTOOL\" convert " + shell_quote(kodim01()) +
                             " - | \"$IMGTOOL\" info -";
    auto text = shell(pipe);
    ASSERT_EQ(text.exit_code, 0) << text;
    EXPECT_THAT(text.out, HasSubstr("768 x 512")) << text;
    EXPECT_THAT(text.out, HasSubstr("pnm")) << text;
    EXPECT_EQ(text.err, "") << text;

    auto json = shell(pipe + " --json");
    ASSERT_EQ(json.exit_code, 0) << json;
    auto j = parse_json(json);
    ASSERT_TRUE(j.is_array() && j.size() == 1) << json;
    EXPECT_EQ(j[0].value("width", 0), 768);
    EXPECT_EQ(j[0].value("height", 0), 512);
    EXPECT_EQ(j[0].value("channels", 0), 3);
    EXPECT_EQ(j[0].value("format", ""), "pnm");
}

TEST_F(Convert, PipeThroughConvertIsBitExact) {
    auto r = shell("\"$IMGTOOL\" convert " + shell_quote(kodim01()) +
                   " - | \"$IMGTOOL\" convert - " + shell_quote(out("piped.png")));
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_TRUE(same_decoded_pixels(kodim01(), out("piped.png")));
    expect_no_temporaries();
}

TEST_F(Convert, EmptyStdinFails) {
    auto r = imgtool({"info", "-"});  // stdin is /dev/null
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("<stdin>")) << r;
}

}  // namespace
}  // namespace imgtool::clitest
