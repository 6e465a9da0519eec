// The context coder's fast paths give the bytes of the shared loop (codec/lossless/context_coder.cpp):
// the spatial ANS encoder in passes (detail/context_encoder.hpp) against the shared per-sample
// loop, its AVX2 row pass against the baseline one, and the streams the encoder wrote before
// these paths existed (the ctx fuzz seeds of tests/fuzz/corpus/ctx, kept, not regenerated)
// decoded and written again byte for byte.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "codec/lossless/context_coder.hpp"
#include "codec/lossless/detail/context_encoder.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image.hpp"
#include "color/core/image_io.hpp"
#include "tests/fuzz/ctx_reference.hpp"

namespace imgtool::codec {
namespace {

// Noise, smooth ramps with noise, and flat blocks with edges (runs), in one image.
Image mixed_image(int w, int h, int c, SampleType type, std::uint32_t seed) {
    auto made = Image::create(w, h, c, type, ColorSpace::srgb);
    Image img = std::move(*made);
    std::mt19937 gen(seed);
    const int maxv = type == SampleType::uint16 ? 65535 : 255;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int k = 0; k < c; ++k) {
                int v;
                if (y < h / 3) {
                    v = int(gen() % std::uint32_t(maxv + 1));
                } else if (y < 2 * h / 3) {
                    v = (x * 3 + y * 2 + k * 40) * (maxv / 255) + int(gen() % 9) - 4;
                } else {
                    v = ((x / 6 + y / 4) % 3 == 0 ? maxv : (x / 9 % 2) * maxv / 3) + (k == 1 && x % 17 == 0 ? 1 : 0);
                }
                v = std::clamp(v, 0, maxv);
                const std::size_t i = std::size_t(x) * std::size_t(c) + std::size_t(k);
                if (type == SampleType::uint16) {
                    img.row_as<std::uint16_t>(y)[i] = std::uint16_t(v);
                } else {
                    img.row_as<std::uint8_t>(y)[i] = std::uint8_t(v);
                }
            }
        }
    }
    return img;
}

struct PathSwitch {  // restores the defaults when a test ends, also on failure
    ~PathSwitch() { ctx::ctx_simd_enabled = true, ctx::ctx_pass_encoder_enabled = true; }
};

TEST(ContextPathsTest, PassEncoderAndSimdGiveTheBytesOfTheSharedLoopAndDecode) {
    PathSwitch restore;
    const std::pair<int, int> sizes[] = {{1, 1}, {2, 7}, {9, 1}, {31, 12}, {100, 30}};
    std::uint32_t seed = 5;
    int compared = 0;
    for (auto [w, h] : sizes) {
        for (int c = 1; c <= 4; ++c) {
            for (SampleType type : {SampleType::uint8, SampleType::uint16}) {
                const Image img = mixed_image(w, h, c, type, seed++);
                for (bool run : {false, true}) {
                    CtxOptions o;
                    o.run_mode = run;
                    const std::string what = std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(c) +
                                             (type == SampleType::uint16 ? " u16" : " u8") + (run ? " run" : "");
                    ctx::ctx_pass_encoder_enabled = false;
                    auto shared = ctx_encode(img.view(), o);
                    ctx::ctx_pass_encoder_enabled = true;
                    ctx::ctx_simd_enabled = false;
                    auto baseline = ctx_encode(img.view(), o);
                    ctx::ctx_simd_enabled = true;
                    auto fast = ctx_encode(img.view(), o);
                    ASSERT_TRUE(shared && baseline && fast) << what;
                    EXPECT_EQ(*baseline, *shared) << what << ": pass encoder (baseline row pass)";
                    EXPECT_EQ(*fast, *shared) << what << ": pass encoder (AVX2 row pass when the CPU has it)";
                    auto dec = ctx_decode(*fast, w, h, c, type);
                    ASSERT_TRUE(dec) << what << ": " << dec.error().describe();
                    EXPECT_TRUE(same_pixels(dec->view(), img.view())) << what;
                    ctx::ctx_simd_enabled = false;  // the decoder's baseline row pass
                    auto dec_baseline = ctx_decode(*fast, w, h, c, type);
                    ctx::ctx_simd_enabled = true;
                    ASSERT_TRUE(dec_baseline) << what << ": " << dec_baseline.error().describe();
                    EXPECT_TRUE(same_pixels(dec_baseline->view(), img.view())) << what << " (baseline row pass)";
                    ++compared;
                }
            }
        }
    }
    EXPECT_EQ(compared, 5 * 4 * 2 * 2);
}

// A photograph crop (the shipped kodim03, 3 channels) too: transform chosen per image.
TEST(ContextPathsTest, PassEncoderGivesTheSharedLoopsBytesOnAPhotograph) {
    PathSwitch restore;
    auto img = read_image(std::string(IMGTOOL_SOURCE_DIR) + "/data/images/kodim03.png");
    ASSERT_TRUE(img) << img.error().describe();
    ctx::ctx_pass_encoder_enabled = false;
    auto shared = ctx_encode(img->view());
    ctx::ctx_pass_encoder_enabled = true;
    auto fast = ctx_encode(img->view());
    ASSERT_TRUE(shared && fast);
    EXPECT_EQ(*fast, *shared);
}

// Every ctx seed (3 shape bytes as fuzz_ctx reads them, then the stream) was written by the
// encoder before the fast paths; it still decodes, and coding the pixels again with the stream's
// own options gives the same bytes.
TEST(ContextPathsTest, StreamsOfTheEarlierEncoderDecodeAndAreWrittenAgainByteForByte) {
    const std::filesystem::path dir = std::filesystem::path(IMGTOOL_SOURCE_DIR) / "tests/fuzz/corpus/ctx";
    int checked = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        auto bytes = read_file_bytes(entry.path().string());
        ASSERT_TRUE(bytes) << name;
        ASSERT_GE(bytes->size(), 7u) << name;
        const std::vector<std::uint8_t>& d = *bytes;
        const int w = d[0] % 65, h = d[1] % 65, c = (d[2] & 3) + 1;
        const SampleType type = (d[2] & 4) ? SampleType::uint16 : SampleType::uint8;
        const bool temporal = (d[2] & 8) != 0;
        const std::vector<std::uint8_t> stream(d.begin() + 3, d.end());
        Image ref;
        if (temporal) ref = ctx_fuzz_reference(w, h, c, type);
        auto img = ctx_decode(stream, w, h, c, type, {}, temporal ? ref.view() : ConstImageView{});
        ASSERT_TRUE(img) << name << ": " << img.error().describe();
        CtxOptions o;
        o.entropy = CtxEntropy(stream[1]);
        o.transform = CtxTransform(stream[2]);
        o.run_mode = (stream[3] & 1) != 0;
        auto again = ctx_encode(img->view(), o, temporal ? ref.view() : ConstImageView{});
        ASSERT_TRUE(again) << name;
        EXPECT_EQ(*again, stream) << name;
        ++checked;
    }
    EXPECT_GE(checked, 9);
}

}  // namespace
}  // namespace imgtool::codec
