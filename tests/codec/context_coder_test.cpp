// The context coder (codec/lossless/context_coder.hpp) and its rANS coder
// (codec/entropy/rans.hpp): exact round trips over shapes, sample types, transforms, entropy
// coders and run mode; compression against the diff chains on photographs; the chain stage and
// the presets; and every kind of damage reported as corrupt_data, never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "codec/entropy/rans.hpp"
#include "codec/lossless/chain.hpp"
#include "codec/lossless/container.hpp"
#include "codec/lossless/context_coder.hpp"
#include "color/core/image.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::codec {
namespace {

// Content kinds: noise (no structure), smooth gradients with noise (photograph-like), flat
// areas with edges (graphics: run mode), and extreme values (range and modulo corners).
enum class Content { noise, smooth, graphic, extremes };

Image make_image(int w, int h, int c, SampleType type, Content content, std::uint32_t seed) {
    auto made = Image::create(w, h, c, type, ColorSpace::srgb);
    Image img = std::move(*made);
    std::mt19937 gen(seed);
    const int maxv = type == SampleType::uint16 ? 65535 : 255;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int k = 0; k < c; ++k) {
                int v = 0;
                switch (content) {
                    case Content::noise: v = int(gen() % std::uint32_t(maxv + 1)); break;
                    case Content::smooth:
                        v = (x * 3 + y * 2 + k * 40) * (maxv / 255) + int(gen() % 7) - 3;
                        break;
                    case Content::graphic:
                        v = ((x / 7 + y / 5) % 3 == 0 ? maxv : (x / 11 % 2) * maxv / 3) + (k == 1 && y % 13 == 0 ? 1 : 0);
                        break;
                    case Content::extremes: v = (gen() & 1) ? maxv : 0; break;
                }
                v = std::clamp(v, 0, maxv);
                if (type == SampleType::uint16) {
                    img.row_as<std::uint16_t>(y)[std::size_t(x) * std::size_t(c) + std::size_t(k)] = std::uint16_t(v);
                } else {
                    img.row_as<std::uint8_t>(y)[std::size_t(x) * std::size_t(c) + std::size_t(k)] = std::uint8_t(v);
                }
            }
        }
    }
    return img;
}

void expect_round_trip(const Image& img, const CtxOptions& o, const std::string& what) {
    auto enc = ctx_encode(img.view(), o);
    ASSERT_TRUE(enc) << what << ": " << enc.error().describe();
    auto dec = ctx_decode(*enc, img.width(), img.height(), img.channels(), img.type());
    ASSERT_TRUE(dec) << what << ": " << dec.error().describe();
    EXPECT_TRUE(same_pixels(dec->view(), img.view())) << what;
}

TEST(ContextCoderTest, RoundTripsEveryShapeTypeTransformAndCoder) {
    const std::pair<int, int> sizes[] = {{1, 1}, {1, 9}, {9, 1}, {2, 2}, {17, 5}, {64, 33}};
    std::uint32_t seed = 1;
    for (auto [w, h] : sizes) {
        for (int c = 1; c <= 4; ++c) {
            for (SampleType type : {SampleType::uint8, SampleType::uint16}) {
                for (Content content : {Content::noise, Content::smooth, Content::graphic, Content::extremes}) {
                    const Image img = make_image(w, h, c, type, content, seed++);
                    for (CtxEntropy e : {CtxEntropy::golomb, CtxEntropy::ans}) {
                        for (bool run : {false, true}) {
                            CtxOptions o;
                            o.entropy = e;
                            o.run_mode = run;
                            const std::string what = std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(c) +
                                                     (type == SampleType::uint16 ? " u16" : " u8") + " content " +
                                                     std::to_string(int(content)) + " entropy " + std::to_string(int(e)) +
                                                     (run ? " run" : "");
                            expect_round_trip(img, o, what);
                            if (c >= 3) {
                                for (CtxTransform t : {CtxTransform::none, CtxTransform::subtract_green, CtxTransform::ycocg_r}) {
                                    o.transform = t;
                                    expect_round_trip(img, o, what + " transform " + std::to_string(int(t)));
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}

TEST(ContextCoderTest, RefusesWhatItCannotCode) {
    EXPECT_EQ(ctx_encode(ConstImageView{}).error().kind, ErrorKind::invalid_argument);
    auto f = Image::create(4, 4, 3, SampleType::float32, ColorSpace::linear_srgb);
    ASSERT_TRUE(f);
    EXPECT_EQ(ctx_encode(f->view()).error().kind, ErrorKind::invalid_argument);
}

// Run mode is what makes flat graphics cheap: far below a bit per pixel, and smaller than
// without it.
TEST(ContextCoderTest, RunModeCodesFlatAreasInFewBits) {
    // Solid rectangles of 32 × 20 pixels in 12 colours with a one-pixel grid line between them.
    auto made = Image::create(256, 128, 3, SampleType::uint8, ColorSpace::srgb);
    ASSERT_TRUE(made);
    Image& img = *made;
    for (int y = 0; y < 128; ++y) {
        for (int x = 0; x < 256; ++x) {
            const bool line = x % 32 == 0 || y % 20 == 0;
            const int k = (x / 32 + 3 * (y / 20)) % 12;
            std::uint8_t* p = img.row_as<std::uint8_t>(y) + 3 * x;
            p[0] = line ? 0 : std::uint8_t(20 * k), p[1] = line ? 0 : std::uint8_t(255 - 15 * k), p[2] = line ? 0 : std::uint8_t(90 + 7 * k);
        }
    }
    for (CtxEntropy e : {CtxEntropy::golomb, CtxEntropy::ans}) {
        CtxOptions with, without;
        with.entropy = without.entropy = e;
        without.run_mode = false;
        const auto a = ctx_encode(img.view(), with), b = ctx_encode(img.view(), without);
        ASSERT_TRUE(a && b);
        EXPECT_LT(a->size(), b->size()) << "entropy " << int(e);
        // Measured: 1.24 bpp (rANS), 1.50 (Golomb); the colour edges every 32 pixels cost the rest.
        EXPECT_LT(8.0 * double(a->size()) / (256.0 * 128.0), 1.6) << "entropy " << int(e);
    }
}

// ---- photographs --------------------------------------------------------------------------------

class ContextCoderKodak : public ::testing::TestWithParam<const char*> {};

// On the Kodak photographs the rANS coder beats the Golomb–Rice codes of the same model, and
// both beat the fast preset (measured: 9.44 / 9.57 / about 10.5 bpp over the six images).
TEST_P(ContextCoderKodak, ContextCodingIsSmallerThanTheDiffChains) {
    auto img = read_image(std::string(IMGTOOL_SOURCE_DIR) + "/data/images/" + GetParam());
    ASSERT_TRUE(img) << img.error().describe();
    auto ans = encode_named(img->view(), "lossless-ctx");
    auto golomb = encode_named(img->view(), "lossless-ctx-golomb");
    auto fast = encode_named(img->view(), "lossless");
    ASSERT_TRUE(ans && golomb && fast);
    EXPECT_LT(ans->payload.size(), golomb->payload.size());
    EXPECT_LT(golomb->payload.size(), fast->payload.size());
    for (const ChainEncoding* e : {&*ans, &*golomb}) {
        const ImageShape shape{img->width(), img->height(), img->channels(), img->type()};
        const auto file = write_container(shape, img->color_space(), *e);
        auto back = decode_container(file);
        ASSERT_TRUE(back) << back.error().describe();
        EXPECT_TRUE(same_pixels(back->view(), img->view()));
    }
    // Measured 10.12 / 7.86 / 10.84 bpp (kodim01 / 03 / 05, the last the hardest of the six).
    EXPECT_LT(8.0 * double(ans->payload.size()) / (double(img->width()) * double(img->height())), 10.95);
}

INSTANTIATE_TEST_SUITE_P(Shipped, ContextCoderKodak, ::testing::Values("kodim01.png", "kodim03.png", "kodim05.png"));

// ---- the chain stage and the presets ------------------------------------------------------------

TEST(ContextCoderTest, IsAChainStageAndPresets) {
    auto chain = parse_chain("ctx");
    ASSERT_TRUE(chain);
    EXPECT_EQ(chain->stages, std::vector<Stage>{Stage::ctx});
    EXPECT_FALSE(parse_chain("diff+ctx"));
    EXPECT_FALSE(parse_chain("huffman+ctx"));
    EXPECT_TRUE(parse_chain("ctx+deflate"));
    EXPECT_TRUE(is_lossless_preset("lossless-ctx"));
    EXPECT_TRUE(is_lossless_preset("lossless-ctx-golomb"));
    EXPECT_FALSE(is_lossless_preset("ctx"));
    EXPECT_EQ(check_chain(*chain, SampleType::float32).error().kind, ErrorKind::invalid_argument);

    const Image img = make_image(40, 30, 4, SampleType::uint16, Content::smooth, 9);
    const ImageShape shape{img.width(), img.height(), img.channels(), img.type()};
    for (const char* name : {"ctx", "ctx+deflate", "lossless-ctx", "lossless-ctx-golomb"}) {
        auto enc = encode_named(img.view(), name);
        ASSERT_TRUE(enc) << name << ": " << enc.error().describe();
        EXPECT_EQ(enc->chain.stages.front(), Stage::ctx);
        const auto file = write_container(shape, img.color_space(), *enc);
        auto back = decode_container(file);
        ASSERT_TRUE(back) << name << ": " << back.error().describe();
        EXPECT_TRUE(same_pixels(back->view(), img.view())) << name;
        EXPECT_EQ(back->color_space(), img.color_space());
    }
}

// ---- damage -------------------------------------------------------------------------------------

TEST(ContextCoderTest, HeaderErrorsNameTheByte) {
    const Image img = make_image(16, 8, 3, SampleType::uint8, Content::smooth, 4);
    const auto enc = *ctx_encode(img.view());
    auto decode = [&](std::vector<std::uint8_t> d) { return ctx_decode(d, 16, 8, 3, SampleType::uint8); };
    struct Case {
        std::size_t at;
        std::uint8_t value;
        const char* says;
    };
    for (const Case& k : {Case{0, 7, "version"}, Case{1, 2, "entropy"}, Case{2, 3, "transform"}, Case{3, 2, "flags"}}) {
        auto d = enc;
        d[k.at] = k.value;
        auto r = decode(d);
        ASSERT_FALSE(r) << k.says;
        EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data);
        EXPECT_NE(r.error().message.find(k.says), std::string::npos) << r.error().message;
    }
    // A colour transform on a grey image is invalid.
    const Image grey = make_image(16, 8, 1, SampleType::uint8, Content::smooth, 4);
    auto g = *ctx_encode(grey.view());
    g[2] = 1;
    EXPECT_EQ(ctx_decode(g, 16, 8, 1, SampleType::uint8).error().kind, ErrorKind::corrupt_data);
    EXPECT_EQ(ctx_decode(std::vector<std::uint8_t>{1, 1}, 16, 8, 3, SampleType::uint8).error().kind, ErrorKind::corrupt_data);
}

// Every truncation is an error (the rANS states must end where they started and every raw bit
// must be used; the Golomb stream must not run out); bit flips never crash and, where the
// stream does not notice, still give an image of the stated shape.
TEST(ContextCoderTest, StressTruncationsAndBitFlipsAreErrorsNotCrashes) {
    std::mt19937 gen(77);
    for (CtxEntropy e : {CtxEntropy::ans, CtxEntropy::golomb}) {
        for (Content content : {Content::smooth, Content::graphic}) {
            const Image img = make_image(23, 11, 3, SampleType::uint8, content, 5);
            CtxOptions o;
            o.entropy = e;
            const auto enc = *ctx_encode(img.view(), o);
            for (std::size_t n = 0; n < enc.size(); ++n) {
                const std::vector<std::uint8_t> cut(enc.begin(), enc.begin() + std::ptrdiff_t(n));
                auto r = ctx_decode(cut, 23, 11, 3, SampleType::uint8);
                ASSERT_FALSE(r) << "cut at " << n << " of " << enc.size();
                EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data);
            }
            int detected = 0, trials = 0;
            for (std::size_t i = 4; i < enc.size(); ++i) {
                for (int bit = 0; bit < 8; bit += 3) {
                    auto d = enc;
                    d[i] ^= std::uint8_t(1u << bit);
                    auto r = ctx_decode(d, 23, 11, 3, SampleType::uint8);
                    ++trials;
                    if (!r) {
                        ++detected;
                        EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data);
                    } else {
                        EXPECT_EQ(r->width(), 23);
                        EXPECT_EQ(r->height(), 11);
                    }
                }
            }
            // Most flips are noticed (the container's CRC catches the rest).
            EXPECT_GT(detected, trials / 2) << "entropy " << int(e);
            (void)gen;
        }
    }
}

// ---- rANS ---------------------------------------------------------------------------------------

TEST(RansTest, NormalizationKeepsEveryUsedSymbolAndSumsToTheTotal) {
    std::mt19937 gen(5);
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<std::uint64_t> counts(std::size_t(1 + gen() % kRansMaxAlphabet));
        for (auto& c : counts) c = gen() % 3 == 0 ? 0 : (trial % 2 ? gen() % 5 : std::uint64_t(gen()) << (gen() % 20));
        const auto f = rans_normalize(counts);
        std::uint32_t sum = 0;
        for (std::size_t s = 0; s < f.size(); ++s) {
            sum += f[s];
            const bool none = std::all_of(counts.begin(), counts.end(), [](auto c) { return c == 0; });
            EXPECT_EQ(f[s] > 0, counts[s] > 0 || (none && s == 0));
        }
        EXPECT_EQ(sum, kRansTotal);
        BitWriter w;
        write_rans_frequencies(w, f);
        const auto bytes = w.finish();
        BitReader r(bytes);
        auto back = read_rans_frequencies(r, kRansMaxAlphabet);
        ASSERT_TRUE(back);
        back->resize(f.size());
        EXPECT_EQ(*back, f);
    }
}

TEST(RansTest, InterleavedStatesRoundTripAndDamageIsReported) {
    std::mt19937 gen(6);
    std::vector<std::uint64_t> c1(20), c2(5);
    for (auto& c : c1) c = 1 + gen() % 1000;
    c2 = {1, 0, 100000, 3, 0};
    const RansTable t1e = *RansTable::from_frequencies(rans_normalize(c1), false),
                    t2e = *RansTable::from_frequencies(rans_normalize(c2), false);
    const RansTable t1d = *RansTable::from_frequencies(rans_normalize(c1), true),
                    t2d = *RansTable::from_frequencies(rans_normalize(c2), true);
    std::vector<unsigned> symbols;
    for (int i = 0; i < 20000; ++i) {
        symbols.push_back(i % 3 == 2 ? (gen() % 7 == 0 ? 0 : (gen() % 9 == 0 ? 3 : 2)) : unsigned(gen() % 20));
    }
    RansEncoder enc(3);
    for (std::size_t i = symbols.size(); i-- > 0;) enc.put(int(i % 3), i % 3 == 2 ? t2e : t1e, symbols[i]);
    const auto stream = enc.finish();
    std::vector<std::uint8_t> storage, storage2, storage3;
    auto dec = RansDecoder::open(stream, 3, storage);
    ASSERT_TRUE(dec);
    for (std::size_t i = 0; i < symbols.size(); ++i) {
        ASSERT_EQ(dec->get(int(i % 3), i % 3 == 2 ? t2d : t1d), symbols[i]) << i;
    }
    EXPECT_TRUE(dec->finish("test"));

    auto short_stream = std::vector<std::uint8_t>(stream.begin(), stream.end() - 2);
    auto d2 = RansDecoder::open(short_stream, 3, storage2);
    ASSERT_TRUE(d2);
    for (std::size_t i = 0; i < symbols.size(); ++i) (void)d2->get(int(i % 3), i % 3 == 2 ? t2d : t1d);
    EXPECT_FALSE(d2->finish("test"));
    EXPECT_FALSE(RansDecoder::open(std::vector<std::uint8_t>(5, 0), 3, storage3));
}

}  // namespace
}  // namespace imgtool::codec

namespace imgtool::codec {
namespace {

// Old files still decode: the container seeds in tests/fuzz/corpus/container were written by
// earlier versions of the encoders (before the ctx and huffman4 stages; they are kept, not
// regenerated) and each is a valid file; every one decodes, and coding its pixels again with its
// own chain gives the same pixels back.
TEST(ContextCoderTest, FilesOfEarlierVersionsStillDecode) {
    const std::string dir = std::string(IMGTOOL_SOURCE_DIR) + "/tests/fuzz/corpus/container/";
    int decoded = 0;
    for (const char* name : {"gray16-huffman-rle.itc", "gray8-1x1-diff-huffman.itc", "gray8-diff-rle-huffman.itc",
                             "grayalpha8-rle.itc", "rgb16-diff-deflate-norct.itc", "rgb8-diff-huffman.itc",
                             "rgb8-lossless.itc", "rgb8-packbits-huffman.itc", "rgba16-diff-packbits.itc",
                             "rgba8-diff.itc", "rgbf-deflate.itc"}) {
        auto bytes = read_file_bytes(dir + name);
        ASSERT_TRUE(bytes) << name << ": " << bytes.error().describe();
        auto info = read_container_info(*bytes);
        ASSERT_TRUE(info) << name << ": " << info.error().describe();
        auto img = decode_container(*bytes);
        ASSERT_TRUE(img) << name << ": " << img.error().describe();
        auto again = encode_chain(img->view(), info->chain);
        ASSERT_TRUE(again) << name;
        const auto file = write_container(info->shape, info->color_space, *again);
        auto back = decode_container(file);
        ASSERT_TRUE(back) << name;
        EXPECT_TRUE(same_pixels(back->view(), img->view())) << name;
        ++decoded;
    }
    EXPECT_EQ(decoded, 11);
}

}  // namespace
}  // namespace imgtool::codec
