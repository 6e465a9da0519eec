// Paletted PNG output: header (colour type 3, bit depth by palette size), PLTE and tRNS, and
// the pixels read back through OpenImageIO (color/core/image_io.hpp) and through libpng directly.
#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>

#include "color/core/file_io.hpp"
#include "color/core/image_io.hpp"
#include "quantize/paletted_png.hpp"
#include "quantize/quantizer.hpp"
#include "quantize/swatch.hpp"
#include "quantize_test_util.hpp"
#include "test_util.hpp"

namespace imgtool::quantize {
namespace {

IndexedImage indexed(int k, bool alpha, int w = 23, int h = 13) {
    const Image img = test::image_of_colors(w, h, alpha ? 4 : 3, test::random_colors(k, alpha, k));
    QuantizeOptions o;
    o.colors = std::max(k, 1);
    return std::move(quantize_image(img.view(), o).value());
}

// IHDR bit depth and colour type (bytes 24 and 25 of the file).
std::pair<int, int> ihdr_depth_and_type(const std::vector<std::uint8_t>& png) {
    return {png.at(24), png.at(25)};
}

bool has_chunk(const std::vector<std::uint8_t>& png, const char* type) {
    return std::search(png.begin(), png.end(), type, type + 4) != png.end();
}

// Decoded with libpng's simplified API to RGBA.
std::vector<std::uint8_t> libpng_rgba(const std::vector<std::uint8_t>& file, int& w, int& h) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    EXPECT_TRUE(png_image_begin_read_from_memory(&image, file.data(), file.size()));
    image.format = PNG_FORMAT_RGBA;
    std::vector<std::uint8_t> out(PNG_IMAGE_SIZE(image));
    EXPECT_TRUE(png_image_finish_read(&image, nullptr, out.data(), 0, nullptr));
    w = int(image.width);
    h = int(image.height);
    png_image_free(&image);
    return out;
}

TEST(PalettedPng, BitDepthFollowsThePaletteSize) {
    EXPECT_EQ(png_bit_depth(1), 1);
    EXPECT_EQ(png_bit_depth(2), 1);
    EXPECT_EQ(png_bit_depth(3), 2);
    EXPECT_EQ(png_bit_depth(4), 2);
    EXPECT_EQ(png_bit_depth(5), 4);
    EXPECT_EQ(png_bit_depth(16), 4);
    EXPECT_EQ(png_bit_depth(17), 8);
    EXPECT_EQ(png_bit_depth(256), 8);
}

TEST(PalettedPng, ReadsBackToTheSamePixelsThroughOiioAndLibpng) {
    const auto dir = imgtool::test::scratch_dir();
    for (bool alpha : {false, true}) {
        for (int k : {1, 2, 3, 4, 9, 16, 17, 100, 256}) {
            const IndexedImage ix = indexed(k, alpha);
            ASSERT_EQ(ix.palette.size(), k);
            const Image want = std::move(expand(ix).value());
            auto file = encode_paletted_png(ix);
            ASSERT_TRUE(file.ok()) << file.error().describe();
            const auto [depth, type] = ihdr_depth_and_type(*file);
            EXPECT_EQ(depth, png_bit_depth(k)) << k;
            EXPECT_EQ(type, 3) << "colour type palette";
            EXPECT_TRUE(has_chunk(*file, "PLTE"));
            EXPECT_EQ(has_chunk(*file, "tRNS"), alpha) << k;

            const std::string path = (dir / ("p" + std::to_string(k) + (alpha ? "a" : "") + ".png")).string();
            ASSERT_TRUE(write_paletted_png(path, ix).ok());
            auto back = read_image(path);
            ASSERT_TRUE(back.ok()) << back.error().describe();
            ASSERT_EQ(back->channels(), alpha ? 4 : 3) << k;
            EXPECT_TRUE(same_pixels(back->view(), want.view())) << "OIIO, k=" << k << " alpha=" << alpha;

            int w = 0, h = 0;
            const auto rgba = libpng_rgba(*file, w, h);
            ASSERT_EQ(w, ix.width);
            ASSERT_EQ(h, ix.height);
            for (std::size_t i = 0; i < ix.indices.size(); ++i) {
                const Rgba8 c = ix.palette.entries[ix.indices[i]];
                ASSERT_EQ((Rgba8{rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], rgba[4 * i + 3]}), c)
                    << "libpng, pixel " << i << " k=" << k;
            }
        }
    }
}

TEST(PalettedPng, QuantizedPhotoRoundTrips) {
    const Image photo = test::kodak_crop("kodim01.png", 200, 120);
    QuantizeOptions o;
    o.colors = 64;
    o.dither = Dither::floyd_steinberg;
    const IndexedImage ix = std::move(quantize_image(photo.view(), o).value());
    auto file = encode_paletted_png(ix);
    ASSERT_TRUE(file.ok());
    auto back = decode_image(*file, "q.png");
    ASSERT_TRUE(back.ok());
    EXPECT_TRUE(same_pixels(back->view(), expand(ix).value().view()));
}

TEST(PalettedPng, FailedWriteLeavesNothing) {
    const auto dir = imgtool::test::scratch_dir();
    const IndexedImage ix = indexed(4, false);
    const std::string path = (dir / "missing" / "x.png").string();
    Status st = write_paletted_png(path, ix);
    ASSERT_FALSE(st.ok());
    EXPECT_FALSE(std::filesystem::exists(path));
    IndexedImage bad = ix;
    bad.indices[3] = 200;
    EXPECT_FALSE(encode_paletted_png(bad).ok());
    IndexedImage empty = ix;
    empty.palette.entries.clear();
    EXPECT_FALSE(encode_paletted_png(empty).ok());
}

TEST(Swatch, OneCellPerEntry) {
    const IndexedImage ix = indexed(20, true);
    auto s = palette_swatch(ix.palette, 8, 16);
    ASSERT_TRUE(s.ok());
    EXPECT_EQ(s->width(), 128);
    EXPECT_EQ(s->height(), 16);
    EXPECT_EQ(s->channels(), 4);
    const Rgba8 c = ix.palette.entries[17];
    const auto* p = s->row_as<std::uint8_t>(8 + 3) + 4 * (8 + 5);
    EXPECT_EQ((Rgba8{p[0], p[1], p[2], p[3]}), c);
}

}  // namespace
}  // namespace imgtool::quantize
