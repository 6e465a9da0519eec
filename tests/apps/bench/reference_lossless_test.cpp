// The reference lossless coders of the benches (apps/bench/reference_lossless.hpp, CharLS,
// libwebp, libjxl; apps/bench/reference_ffv1.hpp, FFV1 by libavcodec): each codes small images
// of the layouts it takes and decodes them exactly, through the same measure_codec the bench
// uses; each test is skipped with a message when its library was not found at configure time.
// Also the lossless benches' default input set (apps/bench/inputs.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "apps/bench/harness.hpp"
#include "apps/bench/inputs.hpp"
#include "apps/bench/reference_ffv1.hpp"
#include "apps/bench/reference_lossless.hpp"

namespace imgtool::bench {
namespace {

// Gradients, a flat block, sharp edges and hash noise in the low bits: every predictor has
// something to do, and alpha (channel 3) is 0 on a quarter of the pixels whose RGB is not 0, so
// a coder that drops colour under transparent alpha is caught.
Image test_image(int width, int height, int channels, std::uint32_t seed = 1) {
    auto img = Image::create(width, height, channels, SampleType::uint8, ColorSpace::srgb);
    EXPECT_TRUE(img.ok());
    for (int y = 0; y < height; ++y) {
        auto* row = img->row_as<std::uint8_t>(y);
        for (int x = 0; x < width; ++x) {
            std::uint32_t h = (std::uint32_t(x) * 73856093u) ^ (std::uint32_t(y) * 19349663u) ^ (seed * 83492791u);
            h = (h ^ (h >> 13)) * 0x5bd1e995u;
            const bool flat = x < width / 3 && y < height / 3;
            for (int c = 0; c < channels; ++c) {
                int v = flat ? 200 : (x * 255 / std::max(1, width - 1) + c * 60 + y * 2) % 256;
                if (!flat) v ^= int((h >> (8 * c)) & 3);
                if (x == width / 2) v = 255 - v;  // an edge
                if (c == 3) v = ((x + y) % 4 == 0) ? 0 : 255 - (x * 3) % 128;
                row[x * channels + c] = std::uint8_t(v);
            }
        }
    }
    return std::move(*img);
}

const CodecMeasureOptions kOnce{{0, 1, 0}, false, false, {}};

// Codes `image` with `coder` through measure_codec; the decode must be exact.
void expect_exact_round_trip(const Image& image, const CoderPair& coder, const std::string& what) {
    SCOPED_TRACE(what + " " + std::to_string(image.width()) + "x" + std::to_string(image.height()) + "x" +
                 std::to_string(image.channels()));
    auto m = measure_codec(image.view(), coder, kOnce);
    ASSERT_TRUE(m.ok()) << m.error().describe();
    EXPECT_TRUE(m->exact);
    EXPECT_EQ(m->max_abs_error, 0.0);
    EXPECT_GT(m->bytes, 0u);
    EXPECT_EQ(m->bytes, m->coded.size());
    // The images are smooth enough that every coder stays below the raw size, once the headers
    // (tens of bytes) are small beside the pixels.
    if (image.width() * image.height() >= 1000) {
        EXPECT_LT(m->bits_per_pixel, 8.0 * image.channels());
    }
}

const int kSizes[][2] = {{1, 1}, {37, 23}, {64, 48}};

TEST(ReferenceLossless, CharlsRoundTripsGreyAndRgbBothInterleaves) {
    if (!charls_available()) GTEST_SKIP() << "built without CharLS (libcharls-dev)";
    for (auto [w, h] : kSizes) {
        const Image grey = test_image(w, h, 1);
        expect_exact_round_trip(grey, charls_coder(grey.view(), CharlsInterleave::line), "charls grey");
        const Image rgb = test_image(w, h, 3);
        expect_exact_round_trip(rgb, charls_coder(rgb.view(), CharlsInterleave::line), "charls line hp1");
        expect_exact_round_trip(rgb, charls_coder(rgb.view(), CharlsInterleave::sample), "charls sample hp1");
    }
}

TEST(ReferenceLossless, CharlsRefusesRgba) {
    if (!charls_available()) GTEST_SKIP() << "built without CharLS (libcharls-dev)";
    const Image rgba = test_image(8, 8, 4);
    auto m = measure_codec(rgba.view(), charls_coder(rgba.view(), CharlsInterleave::line), kOnce);
    EXPECT_FALSE(m.ok());
}

TEST(ReferenceLossless, WebpRoundTripsRgbAndRgbaWithTransparentColour) {
    if (!webp_available()) GTEST_SKIP() << "built without libwebp (libwebp-dev)";
    for (auto [w, h] : kSizes) {
        for (int ch : {3, 4}) {
            const Image img = test_image(w, h, ch);
            expect_exact_round_trip(img, webp_coder(img.view()), "webp");
        }
    }
}

TEST(ReferenceLossless, JxlRoundTripsGreyRgbAndRgbaAtBothEfforts) {
    if (!jxl_available()) GTEST_SKIP() << "built without libjxl (libjxl-dev)";
    for (auto [w, h] : kSizes) {
        for (int ch : {1, 3, 4}) {
            const Image img = test_image(w, h, ch);
            for (int effort : {3, 7}) expect_exact_round_trip(img, jxl_coder(img.view(), effort), "jxl e" + std::to_string(effort));
        }
    }
}

TEST(ReferenceLossless, ReferenceListHasWhatWasBuiltAndCanCodeTheImage) {
    auto names = [](const Image& img) {
        std::vector<std::string> n;
        for (const ReferenceCoder& r : lossless_references(img.view())) n.push_back(r.variant);
        return n;
    };
    std::vector<std::string> rgb, grey;
    if (charls_available()) rgb.push_back("jpeg-ls"), grey.push_back("jpeg-ls");
    if (webp_available()) rgb.push_back("webp");
    if (jxl_available()) {
        for (const char* n : {"jxl-e3", "jxl-e7"}) rgb.push_back(n), grey.push_back(n);
    }
    EXPECT_EQ(names(test_image(4, 4, 3)), rgb);
    EXPECT_EQ(names(test_image(4, 4, 1)), grey);
    auto f = Image::create(4, 4, 3, SampleType::float32);
    ASSERT_TRUE(f.ok());
    EXPECT_TRUE(lossless_references(f->view()).empty()) << "8-bit references take no float image";
}

TEST(ReferenceFfv1, RoundTripsGreyFramesAcrossGops) {
    if (!ffv1_available()) GTEST_SKIP() << "built without libavcodec (libavcodec-dev)";
    std::vector<Image> frames;
    for (std::uint32_t i = 0; i < 5; ++i) frames.push_back(test_image(40, 30, 1, i + 1));
    std::vector<ConstImageView> views;
    for (const Image& f : frames) views.push_back(f.view());
    for (int gop : {1, 2, 16}) {
        SCOPED_TRACE(gop);
        auto m = measure_codec(views, ffv1_coder(gop), kOnce);
        ASSERT_TRUE(m.ok()) << m.error().describe();
        EXPECT_TRUE(m->exact);
        EXPECT_EQ(m->frames.size(), frames.size());
        EXPECT_GT(m->bytes, 0u);
        EXPECT_LT(m->bits_per_pixel, 8.0);
    }
}

TEST(ReferenceFfv1, RefusesRgbFrames) {
    if (!ffv1_available()) GTEST_SKIP() << "built without libavcodec (libavcodec-dev)";
    const Image rgb = test_image(8, 8, 3);
    const std::vector<ConstImageView> views{rgb.view()};
    EXPECT_FALSE(measure_codec(views, ffv1_coder(16), kOnce).ok());
}

// The default input set of `bench codec --lossless` and bench all's codec-lossless area: the
// shipped photographs and synthetic images, every file there, of both kinds.
TEST(LosslessBenchInputs, DefaultSetResolvesToShippedFilesOfBothKinds) {
    namespace fs = std::filesystem;
    const std::string data = std::string(IMGTOOL_SOURCE_DIR) + "/data";
    const auto dirs = default_lossless_inputs(data);
    ASSERT_EQ(dirs.size(), 2u);
    auto files = expand_inputs(dirs);
    ASSERT_TRUE(files.ok()) << files.error().describe();
    std::map<std::string, int> kinds;
    for (const std::string& f : *files) {
        EXPECT_TRUE(fs::is_regular_file(f)) << f;
        ++kinds[input_kind(f)];
    }
    EXPECT_EQ(kinds["photo"], 3) << "data/images: kodim01, 03, 05";
    EXPECT_GE(kinds["synthetic"], 4) << "data/synthetic: renders and graphics";
    EXPECT_TRUE(fs::is_regular_file(data + "/synthetic/README.md")) << "how each file was made";
}

TEST(LosslessBenchInputs, KindIsTheFolderName) {
    EXPECT_EQ(input_kind("data/synthetic/ui.png"), "synthetic");
    EXPECT_EQ(input_kind("/x/synthetic/a.png"), "synthetic");
    EXPECT_EQ(input_kind("data/images/kodim01.png"), "photo");
    EXPECT_EQ(input_kind("synthetic.png"), "photo");
    EXPECT_EQ(input_kind("/x/synthetic-old/a.png"), "photo");
}

TEST(LosslessBenchInputs, MissingFoldersAreBothNamed) {
    const auto dirs = default_lossless_inputs("/nonexistent-imgtool-data");
    ASSERT_EQ(dirs.size(), 2u);
    EXPECT_FALSE(expand_inputs(dirs).ok());
}

}  // namespace
}  // namespace imgtool::bench
