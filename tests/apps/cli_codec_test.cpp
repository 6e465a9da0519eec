// End-to-end tests of `imgtool encode` and `imgtool decode`: the .itc container written and read
// back bit-exactly with the preset and explicit chains, the text and JSON reports, refusals
// (unknown stages, damaged or foreign files) that leave no output, and stdin / stdout.
#include <cmath>

#include "cli_run.hpp"

namespace imgtool::clitest {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;

const std::string kMagic = "\x89ITC\r\n\x1a\n";

class CodecCli : public CliTest {
protected:
    bool exists(const std::string& name) const { return fs::exists(path(name)); }

    void expect_no_temporaries() {
        EXPECT_THAT(leftover_temporaries(scratch()), IsEmpty());
        EXPECT_THAT(leftover_temporaries(tmpdir()), IsEmpty());
    }

    // Encodes kodim03 to out.itc (with --codec if given), asserting success.
    void encode_kodim03(const std::string& codec = {}) {
        std::vector<std::string> args{"encode", kodim03(), "out.itc"};
        if (!codec.empty()) args.insert(args.end(), {"--codec", codec});
        auto r = imgtool(args);
        ASSERT_EQ(r.exit_code, 0) << r;
        ASSERT_TRUE(exists("out.itc")) << r;
    }
};

class CodecEncode : public CodecCli {};
class CodecDecode : public CodecCli {};

// ---- encode -------------------------------------------------------------------------------------

TEST_F(CodecEncode, Kodim03PrintsBitsPerPixel) {
    auto r = imgtool({"encode", kodim03(), "out.itc"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    ASSERT_EQ(r.out_lines().size(), 1u) << r;
    EXPECT_THAT(r.out, StartsWith("out.itc: ")) << r;
    EXPECT_THAT(r.out, HasSubstr(" bits/pixel")) << r;
    EXPECT_THAT(r.out, HasSubstr(std::to_string(fs::file_size(path("out.itc"))) + " bytes")) << r;
    const std::string file = read_bytes(path("out.itc"));
    EXPECT_THAT(file, StartsWith(kMagic));
    expect_no_temporaries();
}

TEST_F(CodecEncode, JsonReportsChainSizeBitsPerPixelAndRatio) {
    auto r = imgtool({"encode", kodim03(), "out.itc", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    auto j = parse_json(r);
    ASSERT_TRUE(j.is_object()) << r;
    for (const char* key : {"chain", "file_bytes", "bits_per_pixel", "ratio"}) {
        EXPECT_TRUE(j.contains(key)) << key << r;
    }
    ASSERT_TRUE(j["chain"].is_string()) << r;
    ASSERT_TRUE(j["file_bytes"].is_number()) << r;
    ASSERT_TRUE(j["bits_per_pixel"].is_number()) << r;
    ASSERT_TRUE(j["ratio"].is_number()) << r;
    // The preset on a photograph: a diff chain.
    EXPECT_THAT(j["chain"].get<std::string>(), StartsWith("diff+")) << r;
    const double bytes = j["file_bytes"].get<double>();
    EXPECT_EQ(bytes, double(fs::file_size(path("out.itc")))) << r;
    EXPECT_NEAR(j["bits_per_pixel"].get<double>(), 8.0 * bytes / (768.0 * 512.0), 1e-9) << r;
    EXPECT_NEAR(j["ratio"].get<double>(), 768.0 * 512.0 * 3.0 / bytes, 1e-9) << r;
    EXPECT_GT(j["ratio"].get<double>(), 1.5) << r;
    EXPECT_LT(j["bits_per_pixel"].get<double>(), 16.0) << r;
}

// encode then decode: the same samples come back, for the preset and explicit chains.
class CodecRoundTrip : public CodecCli, public ::testing::WithParamInterface<const char*> {};

TEST_P(CodecRoundTrip, Kodim03DecodesToTheSamePixels) {
    const std::string codec = GetParam();
    std::vector<std::string> args{"encode", kodim03(), "out.itc", "--json"};
    if (codec != "lossless") args.insert(args.end(), {"--codec", codec});
    auto enc = imgtool(args);
    ASSERT_EQ(enc.exit_code, 0) << enc;
    auto j = parse_json(enc);
    if (codec != "lossless") {
        EXPECT_EQ(j.value("chain", std::string()), codec) << enc;
    }
    auto dec = imgtool({"decode", "out.itc", "back.png"});
    ASSERT_EQ(dec.exit_code, 0) << dec;
    EXPECT_EQ(dec.out, "") << dec;
    EXPECT_EQ(dec.err, "") << dec;
    EXPECT_TRUE(same_decoded_pixels(kodim03(), path("back.png")));
    expect_no_temporaries();
}

INSTANTIATE_TEST_SUITE_P(Codec, CodecRoundTrip,
                         ::testing::Values("lossless", "diff+rle+huffman", "rle-packbits",
                                           "diff+huffman", "deflate"),
                         [](const auto& info) {
                             std::string s = info.param;
                             for (char& c : s) {
                                 if (c == '+' || c == '-') c = '_';
                             }
                             return s;
                         });

// Every layout and integer sample type, and float through the preset (deflate).
struct LayoutCase {
    const char* name;
    int channels;
    const char* type;  // for convert --type
    const char* ext;
};

class CodecRoundTripLayouts : public CodecCli, public ::testing::WithParamInterface<LayoutCase> {};

TEST_P(CodecRoundTripLayouts, AreBitExact) {
    const LayoutCase& c = GetParam();
    write_test_png(path("src8.png"), 37, 23, c.channels);
    const std::string src = std::string("src.") + c.ext;
    auto conv = imgtool({"convert", "src8.png", src, "--type", c.type});
    ASSERT_EQ(conv.exit_code, 0) << conv;
    auto enc = imgtool({"encode", src, "out.itc", "--json"});
    ASSERT_EQ(enc.exit_code, 0) << enc;
    auto j = parse_json(enc);
    if (std::string(c.type) == "float") {
        EXPECT_EQ(j.value("chain", std::string()), "deflate") << enc;
    }
    const std::string back = std::string("back.") + c.ext;
    auto dec = imgtool({"decode", "out.itc", back});
    ASSERT_EQ(dec.exit_code, 0) << dec;
    EXPECT_TRUE(same_decoded_pixels(path(src), path(back)));
}

INSTANTIATE_TEST_SUITE_P(
    Codec, CodecRoundTripLayouts,
    ::testing::Values(LayoutCase{"Gray8", 1, "uint8", "png"}, LayoutCase{"GrayAlpha8", 2, "uint8", "png"},
                      LayoutCase{"Rgba8", 4, "uint8", "png"}, LayoutCase{"Gray16", 1, "uint16", "png"},
                      LayoutCase{"Rgb16", 3, "uint16", "png"}, LayoutCase{"Rgba16", 4, "uint16", "png"},
                      LayoutCase{"RgbFloat", 3, "float", "exr"}, LayoutCase{"RgbaFloat", 4, "float", "exr"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST_F(CodecEncode, FloatWithADiffChainIsRefused) {
    write_test_png(path("src8.png"), 9, 7, 3);
    ASSERT_EQ(imgtool({"convert", "src8.png", "src.exr", "--type", "float"}).exit_code, 0);
    auto r = imgtool({"encode", "src.exr", "out.itc", "--codec", "diff+huffman"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("float")) << r;
    EXPECT_THAT(r.err, HasSubstr("src.exr")) << r;
    EXPECT_FALSE(exists("out.itc"));
    expect_no_temporaries();
}

// Whatever the chain, a successful encode must decode back: RLE stages on raw float RGB(A)
// pixels (12 / 16 bytes each) either work or are refused up front, without an output file.
TEST_F(CodecEncode, RleChainsOnFloatRgbEitherRoundTripOrAreRefused) {
    write_test_png(path("src8.png"), 37, 23, 3);
    ASSERT_EQ(imgtool({"convert", "src8.png", "src.exr", "--type", "float"}).exit_code, 0);
    for (const char* codec : {"rle", "rle-packbits", "rle+huffman"}) {
        fs::remove(path("out.itc"));
        fs::remove(path("back.exr"));
        auto enc = imgtool({"encode", "src.exr", "out.itc", "--codec", codec});
        if (enc.exit_code != 0) {
            EXPECT_EQ(enc.exit_code, 1) << enc;
            EXPECT_THAT(enc.err, StartsWith("imgtool: error: ")) << enc;
            EXPECT_FALSE(exists("out.itc")) << enc;
            continue;
        }
        auto dec = imgtool({"decode", "out.itc", "back.exr"});
        EXPECT_EQ(dec.exit_code, 0) << codec << ": encode succeeded" << enc << "but decode failed"
                                    << dec;
        if (dec.exit_code == 0) {
            EXPECT_TRUE(same_decoded_pixels(path("src.exr"), path("back.exr")));
        }
    }
}

TEST_F(CodecEncode, UnknownStageIsNamedAndNothingIsWritten) {
    for (const char* codec : {"diff+lzw+huffman", "lzw"}) {
        auto r = imgtool({"encode", kodim03(), "out.itc", "--codec", codec});
        EXPECT_EQ(r.exit_code, 1) << r;
        EXPECT_THAT(r.err, StartsWith("imgtool: error: ")) << r;
        EXPECT_THAT(r.err, HasSubstr("'lzw'")) << r;
        EXPECT_EQ(r.out, "") << r;
        EXPECT_FALSE(exists("out.itc")) << r;
    }
    expect_no_temporaries();
}

TEST_F(CodecEncode, MalformedChainsExitOneAndWriteNothing) {
    for (const char* codec : {"diff++huffman", "", "huffman+diff", "huffman+huffman+huffman+huffman+"
                                                                    "huffman+huffman+huffman+huffman+huffman"}) {
        auto r = imgtool({"encode", kodim03(), "out.itc", "--codec", codec});
        EXPECT_EQ(r.exit_code, 1) << r;
        EXPECT_THAT(r.err, StartsWith("imgtool: error: ")) << r;
        EXPECT_FALSE(exists("out.itc")) << r;
    }
}

TEST_F(CodecEncode, MissingInputExitsOneNamingIt) {
    auto r = imgtool({"encode", "missing.png", "out.itc"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("missing.png")) << r;
    EXPECT_FALSE(exists("out.itc"));
}

TEST_F(CodecEncode, ToStdoutWritesTheContainer) {
    auto r = imgtool({"encode", kodim03(), "-"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    ASSERT_GE(r.out.size(), 8u) << r;
    EXPECT_EQ(static_cast<unsigned char>(r.out[0]), 0x89);
    EXPECT_EQ(r.out.substr(1, 3), "ITC");
    EXPECT_THAT(r.out, StartsWith(kMagic));
    // The same bytes as a file output (encoding is deterministic).
    encode_kodim03();
    EXPECT_TRUE(r.out == read_bytes(path("out.itc"))) << "stdout differs from the file";
    EXPECT_EQ(entry_count(scratch()), 2u) << "only tmp/ and out.itc";
}

TEST_F(CodecEncode, HelpShowsExamples) {
    auto r = imgtool({"encode", "--help"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, HasSubstr("Examples")) << r;
    EXPECT_THAT(r.out, HasSubstr("--codec")) << r;
    EXPECT_EQ(r.err, "") << r;
}

TEST_F(CodecEncode, MissingOutputIsAUsageError) {
    auto r = imgtool({"encode", kodim03()});
    EXPECT_EQ(r.exit_code, 2) << r;
    EXPECT_THAT(r.err, HasSubstr("OUT")) << r;
}

// ---- decode -------------------------------------------------------------------------------------

TEST_F(CodecDecode, FromStdinWorks) {
    encode_kodim03();
    auto r = imgtool({"decode", "-", "back.png"}, path("out.itc"));
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    EXPECT_TRUE(same_decoded_pixels(kodim03(), path("back.png")));
}

TEST_F(CodecDecode, ThroughAPipeFromEncode) {
    auto r = shell("\"$IMGTOOL\" encode " + shell_quote(kodim03()) +
                   " - --codec diff+rle+huffman | \"$IMGTOOL\" decode - back.png");
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    EXPECT_TRUE(same_decoded_pixels(kodim03(), path("back.png")));
}

// A damaged container: exit 1, one error line naming the file and the damage, no output file,
// and an existing output left byte for byte as it was.
class CodecDamaged : public CodecCli {
protected:
    void expect_refused(const std::string& damaged, const std::string& damage) {
        auto r = imgtool({"decode", damaged, "back.png"});
        EXPECT_EQ(r.exit_code, 1) << r;
        EXPECT_THAT(r.err, StartsWith("imgtool: error: " + damaged + ": ")) << r;
        EXPECT_THAT(r.err, HasSubstr(damage)) << r;
        EXPECT_EQ(r.out, "") << r;
        EXPECT_FALSE(exists("back.png")) << r;

        const std::string previous = "previous contents, not a PNG";
        write_bytes(path("keep.png"), previous);
        auto again = imgtool({"decode", damaged, "keep.png"});
        EXPECT_EQ(again.exit_code, 1) << again;
        EXPECT_EQ(read_bytes(path("keep.png")), previous) << again;
        expect_no_temporaries();
    }
};

TEST_F(CodecDamaged, TruncatedContainerSaysTruncated) {
    encode_kodim03("diff+rle+huffman");
    const std::string file = read_bytes(path("out.itc"));
    write_bytes(path("cut.itc"), file.substr(0, file.size() / 2));
    expect_refused("cut.itc", "truncated");
    write_bytes(path("head.itc"), file.substr(0, 20));
    expect_refused("head.itc", "truncated");
    write_bytes(path("nocrc.itc"), file.substr(0, file.size() - 1));
    expect_refused("nocrc.itc", "truncated");
}

TEST_F(CodecDamaged, BitFlipSaysCrc) {
    encode_kodim03();
    std::string file = read_bytes(path("out.itc"));
    file[file.size() / 2] = char(file[file.size() / 2] ^ 0x10);
    write_bytes(path("flip.itc"), file);
    expect_refused("flip.itc", "CRC");
}

TEST_F(CodecDamaged, TruncatedOnStdinNamesStdin) {
    encode_kodim03();
    const std::string file = read_bytes(path("out.itc"));
    write_bytes(path("cut.itc"), file.substr(0, file.size() - 100));
    auto r = imgtool({"decode", "-", "back.png"}, path("cut.itc"));
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("<stdin>")) << r;
    EXPECT_THAT(r.err, HasSubstr("truncated")) << r;
    EXPECT_FALSE(exists("back.png")) << r;
}

// decode reads through the format registry like every subcommand: a PNG is decoded as it is.
TEST_F(CodecDecode, PngIsReadThroughTheRegistry) {
    auto r = imgtool({"decode", kodim03(), "back.ppm"});
    EXPECT_EQ(r.exit_code, 0) << r;
    auto c = imgtool({"compare", kodim03(), "back.ppm", "--json"});
    ASSERT_EQ(c.exit_code, 0) << c;
    EXPECT_EQ(parse_json(c).value("mse", -1.0), 0.0) << c;
}

TEST_F(CodecDecode, GarbageIsNoImage) {
    write_bytes(path("junk.itc"), "this is not an image file at all");
    auto r = imgtool({"decode", path("junk.itc"), "back.png"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("junk.itc")) << r;
    EXPECT_FALSE(exists("back.png")) << r;
}

TEST_F(CodecDecode, EmptyAndMissingFilesExitOne) {
    write_bytes(path("empty.itc"), "");
    auto r = imgtool({"decode", "empty.itc", "back.png"});
    EXPECT_EQ(r.exit_code, 1) << r;
    EXPECT_THAT(r.err, HasSubstr("empty.itc")) << r;
    auto m = imgtool({"decode", "missing.itc", "back.png"});
    EXPECT_EQ(m.exit_code, 1) << m;
    EXPECT_THAT(m.err, HasSubstr("missing.itc")) << m;
    EXPECT_FALSE(exists("back.png"));
}

TEST_F(CodecDecode, HelpShowsExamples) {
    auto r = imgtool({"decode", "--help"});
    ASSERT_EQ(r.exit_code, 0) << r;
    EXPECT_THAT(r.out, HasSubstr("Examples")) << r;
    EXPECT_EQ(r.err, "") << r;
}

}  // namespace
}  // namespace imgtool::clitest
