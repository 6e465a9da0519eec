// Codec chains and the `lossless` preset: bit-exact round trips (encode_chain -> decode_chain and
// through the .itc container) of every chain the CLI offers on generated images of many shapes,
// channel counts, sample types and contents, and on the Kodak photographs; the preset's choices;
// parse_chain / check_chain refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "codec/lossless/chain.hpp"
#include "codec/lossless/container.hpp"
#include "color/core/image.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::codec {
namespace {

// ---- generated images ---------------------------------------------------------------------------

enum class Content { constant, noise, gradient, blocks };

const char* content_name(Content c) {
    switch (c) {
        case Content::constant: return "constant";
        case Content::noise: return "noise";
        case Content::gradient: return "gradient";
        case Content::blocks: return "blocks";
    }
    return "?";
}

constexpr Content kContents[] = {Content::constant, Content::noise, Content::gradient,
                                 Content::blocks};

struct Size {
    int w, h;
};
constexpr Size kSizes[] = {{1, 1}, {2, 1}, {1, 7}, {13, 5}, {64, 48}, {257, 131}};
constexpr SampleType kTypes[] = {SampleType::uint8, SampleType::uint16, SampleType::float32};

std::string describe(int w, int h, int channels, SampleType type, Content content) {
    return std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(channels) + " " +
           std::string(to_string(type)) + " " + content_name(content);
}

// A value in [0, 1] for pixel (x, y), channel c, of the smooth / constant / blocky contents.
double unit_value(Content content, int x, int y, int c, int w, int h) {
    switch (content) {
        case Content::constant: return 0.3 + 0.13 * c;
        case Content::gradient: {
            const double fx = w > 1 ? double(x) / (w - 1) : 0.0;
            const double fy = h > 1 ? double(y) / (h - 1) : 0.0;
            return std::clamp(0.55 * fx + 0.35 * fy + 0.025 * c, 0.0, 1.0);
        }
        case Content::blocks: {
            // 8x8 blocks, each one of four colours (a palette per channel).
            static constexpr double kPalette[4][4] = {{0.0, 0.2, 0.9, 1.0},
                                                      {0.5, 0.5, 0.1, 1.0},
                                                      {1.0, 0.0, 0.0, 0.5},
                                                      {0.25, 0.75, 0.6, 1.0}};
            const std::uint32_t bx = std::uint32_t(x / 8), by = std::uint32_t(y / 8);
            const std::uint32_t hash = (bx * 73856093u) ^ (by * 19349663u);
            return kPalette[(hash >> 3) % 4][c];
        }
        case Content::noise: break;
    }
    return 0.0;
}

Image make_image(int w, int h, int channels, SampleType type, Content content,
                 std::uint32_t seed) {
    auto made = Image::create(w, h, channels, type, ColorSpace::srgb);
    EXPECT_TRUE(made) << made.error().describe();
    Image img = std::move(*made);
    std::mt19937 rng(seed);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < channels; ++c) {
                const std::size_t i = std::size_t(x) * channels + c;
                const double u = unit_value(content, x, y, c, w, h);
                switch (type) {
                    case SampleType::uint8:
                        img.row_as<std::uint8_t>(y)[i] =
                            content == Content::noise ? std::uint8_t(rng())
                                                      : std::uint8_t(std::lround(u * 255));
                        break;
                    case SampleType::uint16:
                        img.row_as<std::uint16_t>(y)[i] =
                            content == Content::noise ? std::uint16_t(rng())
                                                      : std::uint16_t(std::lround(u * 65535));
                        break;
                    case SampleType::float32: {
                        float f = float(u);
                        if (content == Content::noise) {
                            // Mostly values in [0, 1], every 8th an arbitrary bit pattern (NaNs,
                            // infinities, negatives, denormals): the chains carry bits, not values.
                            const std::uint32_t r = std::uint32_t(rng());
                            if (r % 8 == 0) {
                                const std::uint32_t bits = std::uint32_t(rng());
                                std::memcpy(&f, &bits, sizeof f);
                            } else {
                                f = float(r >> 8) / float(1 << 24);
                            }
                        }
                        img.row_as<float>(y)[i] = f;
                        break;
                    }
                }
            }
        }
    }
    return img;
}

ImageShape shape_of(ConstImageView v) { return {v.width(), v.height(), v.channels(), v.type()}; }

// The chains under test; "lossless" is the preset (encode_lossless).
constexpr const char* kChains[] = {
    "rle",          "rle-packbits",     "huffman",          "deflate",
    "diff",         "diff+huffman",     "diff+rle+huffman", "diff+rle-packbits+huffman",
    "diff+deflate", "rle+huffman",      "huffman+deflate",  "diff+huffman4",
    "huffman4",     "diff+rle+huffman4", "lossless"};

Chain chain_from(const std::string& text) {
    auto c = parse_chain(text);
    EXPECT_TRUE(c) << text << ": " << c.error().describe();
    return c ? *c : Chain{};
}

bool starts_with_diff(const Chain& c) { return !c.stages.empty() && c.stages.front() == Stage::diff; }

bool has_stage(const Chain& c, Stage s) {
    return std::find(c.stages.begin(), c.stages.end(), s) != c.stages.end();
}

Result<ChainEncoding> encode(ConstImageView image, const std::string& chain) {
    if (chain == "lossless") return encode_lossless(image);
    return encode_chain(image, chain_from(chain));
}

// Encodes `image` with `chain` and decodes it twice: with decode_chain from the encoding, and
// from the serialised container. Both must give back every sample bit.
::testing::AssertionResult round_trips(const Image& image, const std::string& chain,
                                       ChainEncoding* encoding_out = nullptr) {
    auto enc = encode(image.view(), chain);
    if (!enc) return ::testing::AssertionFailure() << "encode: " << enc.error().describe();
    if (chain != "lossless" && enc->chain != chain_from(chain)) {
        return ::testing::AssertionFailure() << "encoding reports chain " << enc->chain.to_string();
    }
    if (enc->stage_input_bytes.size() != enc->chain.stages.size()) {
        return ::testing::AssertionFailure()
               << enc->stage_input_bytes.size() << " stage sizes for " << enc->chain.stages.size()
               << " stages";
    }
    if (enc->stage_input_bytes.front() != image.size_bytes()) {
        return ::testing::AssertionFailure() << "first stage consumed " << enc->stage_input_bytes[0]
                                             << " bytes, the image has " << image.size_bytes();
    }
    const ImageShape shape = shape_of(image.view());
    auto back = decode_chain(enc->chain, enc->stage_input_bytes, enc->payload, shape);
    if (!back) return ::testing::AssertionFailure() << "decode_chain: " << back.error().describe();
    if (!same_pixels(image.view(), back->view())) {
        return ::testing::AssertionFailure() << "decode_chain gives other samples";
    }
    const std::vector<std::uint8_t> file = write_container(shape, image.color_space(), *enc);
    auto from_file = decode_container(file);
    if (!from_file) {
        return ::testing::AssertionFailure() << "decode_container: " << from_file.error().describe();
    }
    if (!same_pixels(image.view(), from_file->view())) {
        return ::testing::AssertionFailure() << "decode_container gives other samples";
    }
    if (from_file->color_space() != image.color_space()) {
        return ::testing::AssertionFailure() << "decode_container loses the colour-space tag";
    }
    if (encoding_out) *encoding_out = std::move(*enc);
    return ::testing::AssertionSuccess();
}

std::string test_name(const std::string& chain) {
    std::string s = chain;
    for (char& c : s) {
        if (c == '+' || c == '-') c = '_';
    }
    return s;
}

// ---- round trips of every chain -----------------------------------------------------------------

class ChainRoundTrip : public ::testing::TestWithParam<const char*> {};

// Every size x channels x type x content; diff chains refuse float images.
TEST_P(ChainRoundTrip, GeneratedImagesAreBitExact) {
    const std::string chain = GetParam();
    const bool is_preset = chain == "lossless";
    const bool diff = !is_preset && starts_with_diff(chain_from(chain));
    std::vector<std::string> failed;  // every failing case, listed at the end
    std::uint32_t seed = 1;
    for (Size size : kSizes) {
        for (int channels = 1; channels <= 4; ++channels) {
            for (SampleType type : kTypes) {
                for (Content content : kContents) {
                    const std::string what = describe(size.w, size.h, channels, type, content);
                    const Image img = make_image(size.w, size.h, channels, type, content, seed++);
                    if (diff && type == SampleType::float32) {
                        Status st = check_chain(chain_from(chain), type);
                        ASSERT_FALSE(st) << what;
                        EXPECT_EQ(st.error().kind, ErrorKind::invalid_argument) << what;
                        auto enc = encode_chain(img.view(), chain_from(chain));
                        ASSERT_FALSE(enc) << what;
                        EXPECT_EQ(enc.error().kind, ErrorKind::invalid_argument) << what;
                        continue;
                    }
                    ChainEncoding enc;
                    auto ok = round_trips(img, chain, &enc);
                    if (!ok) {
                        // The first few in full, the rest in the summary below.
                        if (failed.size() < 5) ADD_FAILURE() << chain << " on " << what << ": " << ok.message();
                        failed.push_back(what);
                        continue;
                    }
                    if (!is_preset) continue;
                    // The preset codes with huffman4 (12-bit codes, four streams: fast decoding),
                    // which can cost a little against diff+huffman's 15-bit codes on noise; below
                    // 256 KiB of residuals it tries diff+huffman as well and is never larger.
                    if (type == SampleType::float32) {
                        EXPECT_EQ(enc.chain.to_string(), "deflate") << what;
                    } else {
                        auto dh = encode_chain(img.view(), chain_from("diff+huffman"));
                        ASSERT_TRUE(dh) << what;
                        const std::size_t allowed =
                            img.size_bytes() + std::size_t(img.height()) < (std::size_t{256} << 10)
                                ? dh->payload.size()
                                : dh->payload.size() + dh->payload.size() / 100;
                        EXPECT_LE(enc.payload.size(), allowed)
                            << what << ": preset chose " << enc.chain.to_string();
                        EXPECT_TRUE(starts_with_diff(enc.chain)) << what;
                    }
                }
            }
        }
    }
    if (!failed.empty()) {
        std::string list;
        for (const auto& f : failed) list += "\n  " + f;
        ADD_FAILURE() << chain << ": " << failed.size() << " images do not round-trip:" << list;
    }
}

// Each stage's recorded input size is the output size of the chain's prefix before it.
TEST_P(ChainRoundTrip, StageSizesAreThePrefixOutputs) {
    const std::string chain = GetParam();
    if (chain == "lossless") GTEST_SKIP() << "the preset's chain is checked as an ordinary chain";
    const Chain c = chain_from(chain);
    for (int channels : {1, 3, 4}) {
        const Image img = make_image(64, 48, channels, SampleType::uint16, Content::gradient, 7);
        auto enc = encode_chain(img.view(), c);
        ASSERT_TRUE(enc) << enc.error().describe();
        ASSERT_EQ(enc->stage_input_bytes.size(), c.stages.size());
        EXPECT_EQ(enc->stage_input_bytes[0], img.size_bytes());
        for (std::size_t k = 1; k < c.stages.size(); ++k) {
            Chain prefix = c;
            prefix.stages.resize(k);
            auto p = encode_chain(img.view(), prefix);
            ASSERT_TRUE(p) << prefix.to_string();
            EXPECT_EQ(enc->stage_input_bytes[k], p->payload.size()) << "stage " << k;
        }
        // Encoding is deterministic.
        auto again = encode_chain(img.view(), c);
        ASSERT_TRUE(again);
        EXPECT_EQ(again->payload, enc->payload);
        EXPECT_EQ(again->stage_input_bytes, enc->stage_input_bytes);
    }
}

// A region view (stride larger than its rows) codes like its packed copy.
TEST_P(ChainRoundTrip, RegionViewsCodeLikeTheirPackedCopy) {
    const std::string chain = GetParam();
    const Image big = make_image(40, 30, 3, SampleType::uint8, Content::noise, 11);
    auto region = big.view().region(5, 3, 17, 11);
    ASSERT_TRUE(region);
    auto packed = Image::copy_of(*region);
    ASSERT_TRUE(packed);
    auto a = encode(*region, chain);
    auto b = encode(packed->view(), chain);
    ASSERT_TRUE(a) << a.error().describe();
    ASSERT_TRUE(b) << b.error().describe();
    EXPECT_EQ(a->chain, b->chain);
    EXPECT_EQ(a->payload, b->payload);
    auto back = decode_chain(a->chain, a->stage_input_bytes, a->payload, shape_of(*region));
    ASSERT_TRUE(back) << back.error().describe();
    EXPECT_TRUE(same_pixels(*region, back->view()));
}

INSTANTIATE_TEST_SUITE_P(Chain, ChainRoundTrip, ::testing::ValuesIn(kChains),
                         [](const auto& info) { return test_name(info.param); });

// Without the colour transform (flag clear) diff chains are just as exact.
TEST(ChainRct, DiffChainsWithoutRctAreBitExact) {
    for (const char* text : {"diff", "diff+huffman", "diff+rle+huffman", "diff+deflate"}) {
        Chain chain = chain_from(text);
        chain.rct = false;
        std::uint32_t seed = 100;
        for (int channels = 1; channels <= 4; ++channels) {
            for (SampleType type : {SampleType::uint8, SampleType::uint16}) {
                for (Content content : kContents) {
                    const Image img = make_image(13, 5, channels, type, content, seed++);
                    auto enc = encode_chain(img.view(), chain);
                    ASSERT_TRUE(enc) << enc.error().describe();
                    EXPECT_FALSE(enc->chain.rct);
                    auto back =
                        decode_chain(chain, enc->stage_input_bytes, enc->payload, shape_of(img.view()));
                    ASSERT_TRUE(back) << back.error().describe();
                    EXPECT_TRUE(same_pixels(img.view(), back->view()))
                        << text << " on " << describe(13, 5, channels, type, content);
                    auto file = decode_container(write_container(shape_of(img.view()),
                                                                 ColorSpace::unknown, *enc));
                    ASSERT_TRUE(file) << file.error().describe();
                    EXPECT_TRUE(same_pixels(img.view(), file->view()));
                }
            }
        }
    }
}

// An RLE stage right after the raw samples runs on whole pixels: 12 bytes for float RGB, 16 for
// float RGBA. Those images must round-trip like every other (or be refused by encode_chain);
// an encoding that reports success but cannot be decoded loses the image.
TEST(ChainFloat, RleStagesOnRawFloatRgbAndRgbaPixelsRoundTrip) {
    for (const char* text : {"rle", "rle-packbits", "rle+huffman", "rle-packbits+deflate"}) {
        for (int channels : {3, 4}) {
            const Image img = make_image(13, 5, channels, SampleType::float32, Content::blocks, 4);
            const std::string what = std::string(text) + " on " +
                                     describe(13, 5, channels, SampleType::float32, Content::blocks);
            auto enc = encode_chain(img.view(), chain_from(text));
            if (!enc) {
                EXPECT_EQ(enc.error().kind, ErrorKind::invalid_argument) << what;
                continue;
            }
            EXPECT_FALSE(enc->payload.empty()) << what;
            EXPECT_GT(enc->stage_input_bytes.size() > 1 ? enc->stage_input_bytes[1] : 1u, 0u)
                << what << ": the RLE stage produced nothing";
            auto back = decode_chain(enc->chain, enc->stage_input_bytes, enc->payload,
                                     shape_of(img.view()));
            ASSERT_TRUE(back) << what << ": encode_chain succeeded, decode_chain says "
                              << back.error().describe();
            EXPECT_TRUE(same_pixels(img.view(), back->view())) << what;
        }
    }
}

// ---- the preset ---------------------------------------------------------------------------------

// Flat and blocky images: the residuals are mostly zero runs, where a per-byte Huffman code
// cannot go below 1 bit; the preset must find rle or deflate and beat diff+huffman.
TEST(ChainPreset, FlatAndBlockyImagesUseRleOrDeflateAndBeatDiffHuffman) {
    struct Case {
        int w, h, channels;
        SampleType type;
        Content content;
    };
    const Case cases[] = {{257, 131, 3, SampleType::uint8, Content::blocks},
                          {257, 131, 4, SampleType::uint8, Content::blocks},
                          {257, 131, 1, SampleType::uint16, Content::blocks},
                          {64, 48, 3, SampleType::uint8, Content::constant},
                          {257, 131, 3, SampleType::uint16, Content::constant}};
    for (const Case& c : cases) {
        const std::string what = describe(c.w, c.h, c.channels, c.type, c.content);
        const Image img = make_image(c.w, c.h, c.channels, c.type, c.content, 5);
        auto preset = encode_lossless(img.view());
        auto dh = encode_chain(img.view(), chain_from("diff+huffman"));
        ASSERT_TRUE(preset) << what;
        ASSERT_TRUE(dh) << what;
        EXPECT_TRUE(has_stage(preset->chain, Stage::rle) ||
                    has_stage(preset->chain, Stage::rle_packbits) ||
                    has_stage(preset->chain, Stage::deflate))
            << what << ": preset chose " << preset->chain.to_string();
        EXPECT_LT(preset->payload.size(), dh->payload.size())
            << what << ": preset chose " << preset->chain.to_string();
        EXPECT_TRUE(round_trips(img, "lossless")) << what;
    }
}

TEST(ChainPreset, RefusesEmptyImages) {
    auto r = encode_lossless(ConstImageView{});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().kind, ErrorKind::invalid_argument);
}

// ---- the Kodak photographs ----------------------------------------------------------------------

class ChainKodak : public ::testing::TestWithParam<const char*> {};

TEST_P(ChainKodak, PhotographsRoundTripAndPresetIsNoWorseThanDiffHuffman) {
    const std::string file = std::string(IMGTOOL_SOURCE_DIR) + "/data/images/" + GetParam();
    auto img = read_image(file);
    ASSERT_TRUE(img) << img.error().describe();
    ASSERT_EQ(img->width() * img->height(), 768 * 512);
    const double pixels = double(img->width()) * img->height();
    std::size_t sizes[4] = {};
    const char* chains[] = {"diff+huffman", "diff+rle+huffman", "rle-packbits", "lossless"};
    for (int i = 0; i < 4; ++i) {
        ChainEncoding enc;
        ASSERT_TRUE(round_trips(*img, chains[i], &enc)) << chains[i];
        sizes[i] =
            write_container(shape_of(img->view()), img->color_space(), enc).size();
        RecordProperty(test_name(chains[i]) + "_bpp", std::to_string(8.0 * double(sizes[i]) / pixels));
    }
    EXPECT_LE(sizes[3], sizes[0]) << "preset vs diff+huffman";
    EXPECT_LT(sizes[0], sizes[2]) << "diff+huffman beats PackBits on a photograph";
    if (std::string(GetParam()) == "kodim01.png") {
        EXPECT_LT(8.0 * double(sizes[0]) / pixels, 12.0) << "diff+huffman bits/pixel on kodim01";
    }
}

INSTANTIATE_TEST_SUITE_P(Chain, ChainKodak,
                         ::testing::Values("kodim01.png", "kodim03.png", "kodim05.png"),
                         [](const auto& info) { return std::string(info.param).substr(0, 7); });

// ---- parse_chain / check_chain / encode_chain refusals -------------------------------------------

TEST(ChainParse, ValidChainsParseAndPrintBack) {
    for (const char* text :
         {"rle", "rle-packbits", "huffman", "deflate", "diff", "diff+huffman", "diff+rle+huffman",
          "diff+rle-packbits+huffman", "diff+deflate", "rle+huffman", "huffman+deflate",
          "huffman+huffman", "rle+rle-packbits+deflate+huffman", "diff+huffman4",
          "rle+huffman4",
          "diff+rle+rle+rle+rle+rle+rle+huffman"}) {
        auto c = parse_chain(text);
        ASSERT_TRUE(c) << text << ": " << c.error().describe();
        EXPECT_EQ(c->to_string(), text);
        EXPECT_TRUE(c->rct);
        EXPECT_TRUE(check_chain(*c, SampleType::uint8)) << text;
    }
    auto c = parse_chain("diff+rle-packbits+huffman");
    ASSERT_TRUE(c);
    EXPECT_EQ(c->stages,
              (std::vector<Stage>{Stage::diff, Stage::rle_packbits, Stage::huffman}));
    // Stage ids are part of the file format.
    EXPECT_EQ(int(Stage::rle), 1);
    EXPECT_EQ(int(Stage::rle_packbits), 2);
    EXPECT_EQ(int(Stage::diff), 3);
    EXPECT_EQ(int(Stage::huffman), 4);
    EXPECT_EQ(int(Stage::deflate), 5);
}

void expect_parse_error(const std::string& text, const std::string& mentions = {}) {
    auto c = parse_chain(text);
    ASSERT_FALSE(c) << "'" << text << "' parsed as " << c->to_string();
    EXPECT_EQ(c.error().kind, ErrorKind::invalid_argument) << text;
    EXPECT_FALSE(c.error().message.empty()) << text;
    if (!mentions.empty()) {
        EXPECT_NE(c.error().message.find(mentions), std::string::npos)
            << "'" << text << "': " << c.error().message;
    }
}

TEST(ChainParse, UnknownStagesAreNamed) {
    expect_parse_error("lzw", "'lzw'");
    expect_parse_error("diff+lzw+huffman", "'lzw'");
    expect_parse_error("diff+Huffman", "'Huffman'");
    expect_parse_error("rle-packbit", "'rle-packbit'");
    expect_parse_error("lossless");  // the preset is not a stage
    expect_parse_error("diff+huffman ", "'huffman '");
    expect_parse_error("diff,huffman");
}

TEST(ChainParse, EmptyPartsAreRefused) {
    for (const char* text : {"", "+", "diff++huffman", "+huffman", "huffman+", "diff+huffman++"}) {
        expect_parse_error(text);
    }
}

TEST(ChainParse, DiffOnlyFirst) {
    expect_parse_error("huffman+diff", "diff");
    expect_parse_error("diff+diff", "diff");
    expect_parse_error("rle+diff+huffman", "diff");
}

TEST(ChainParse, AtMostEightStages) {
    std::string eight = "diff";
    for (int i = 1; i < 8; ++i) eight += "+huffman";
    auto ok = parse_chain(eight);
    ASSERT_TRUE(ok) << ok.error().describe();
    EXPECT_EQ(ok->stages.size(), kMaxChainStages);
    expect_parse_error(eight + "+huffman", "8");
    expect_parse_error("rle+rle+rle+rle+rle+rle+rle+rle+rle");
    std::string many = "huffman";
    for (int i = 0; i < 100; ++i) many += "+huffman";
    expect_parse_error(many);
}

TEST(ChainCheck, RefusesBadChainsTyped) {
    const Image img = make_image(4, 3, 3, SampleType::uint8, Content::noise, 3);
    const Image flt = make_image(4, 3, 3, SampleType::float32, Content::gradient, 3);
    const Chain empty{{}, true};
    const Chain nine{std::vector<Stage>(9, Stage::huffman), true};
    const Chain diff_second{{Stage::huffman, Stage::diff}, true};
    for (const Chain* c : {&empty, &nine, &diff_second}) {
        Status st = check_chain(*c, SampleType::uint8);
        ASSERT_FALSE(st) << c->to_string();
        EXPECT_EQ(st.error().kind, ErrorKind::invalid_argument);
        auto enc = encode_chain(img.view(), *c);
        ASSERT_FALSE(enc) << c->to_string();
        EXPECT_EQ(enc.error().kind, ErrorKind::invalid_argument);
    }
    // diff needs integer samples; the other stages take float.
    for (const char* text : {"diff", "diff+huffman", "diff+rle+huffman", "diff+deflate"}) {
        Status st = check_chain(chain_from(text), SampleType::float32);
        ASSERT_FALSE(st) << text;
        EXPECT_EQ(st.error().kind, ErrorKind::invalid_argument);
        EXPECT_NE(st.error().message.find("float"), std::string::npos) << st.error().message;
        EXPECT_TRUE(check_chain(chain_from(text), SampleType::uint16)) << text;
        auto enc = encode_chain(flt.view(), chain_from(text));
        ASSERT_FALSE(enc) << text;
        EXPECT_EQ(enc.error().kind, ErrorKind::invalid_argument);
    }
    for (const char* text : {"rle", "rle-packbits", "huffman", "deflate", "rle+huffman"}) {
        EXPECT_TRUE(check_chain(chain_from(text), SampleType::float32)) << text;
    }
    auto none = encode_chain(ConstImageView{}, chain_from("huffman"));
    ASSERT_FALSE(none);
    EXPECT_EQ(none.error().kind, ErrorKind::invalid_argument);
}

// decode_chain is handed what a container states; inconsistent statements are corrupt data.
TEST(ChainDecode, InconsistentArgumentsAreTypedErrors) {
    const Image img = make_image(13, 5, 3, SampleType::uint8, Content::gradient, 9);
    const ImageShape shape = shape_of(img.view());
    const Chain chain = chain_from("diff+rle+huffman");
    auto enc = encode_chain(img.view(), chain);
    ASSERT_TRUE(enc);
    const auto& sizes = enc->stage_input_bytes;
    const auto& payload = enc->payload;

    auto kind_of = [](const Result<Image>& r) { return r ? std::string("ok") : to_string(r.error().kind); };
    // Size table of the wrong length.
    std::vector<std::uint64_t> short_sizes(sizes.begin(), sizes.end() - 1);
    EXPECT_EQ(kind_of(decode_chain(chain, short_sizes, payload, shape)), "corrupt-data");
    // A chain the type cannot have.
    EXPECT_EQ(kind_of(decode_chain(chain, sizes, payload,
                                   {shape.width, shape.height, 3, SampleType::float32})),
              "corrupt-data");
    EXPECT_EQ(kind_of(decode_chain(Chain{{}, true}, {}, payload, shape)), "corrupt-data");
    // Empty or negative dimensions.
    EXPECT_NE(kind_of(decode_chain(chain, sizes, payload, {0, 5, 3, SampleType::uint8})), "ok");
    EXPECT_NE(kind_of(decode_chain(chain, sizes, payload, {13, -1, 3, SampleType::uint8})), "ok");
    // Beyond the pixel limit.
    EXPECT_EQ(kind_of(decode_chain(chain, sizes, payload, shape, ImageLimits{64})),
              "limit-exceeded");
    // Stage sizes beyond the bound: no allocation, limit_exceeded.
    std::vector<std::uint64_t> huge = sizes;
    huge[2] = std::uint64_t{1} << 62;
    EXPECT_EQ(kind_of(decode_chain(chain, huge, payload, shape)), "limit-exceeded");
    // Truncated payloads.
    for (std::size_t n = 0; n < payload.size(); ++n) {
        std::span<const std::uint8_t> cut(payload.data(), n);
        EXPECT_EQ(kind_of(decode_chain(chain, sizes, cut, shape)), "corrupt-data") << n;
    }
    EXPECT_EQ(kind_of(decode_chain(chain, sizes, payload, shape)), "ok");
}

}  // namespace
}  // namespace imgtool::codec
