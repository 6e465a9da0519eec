// Image file I/O through OpenImageIO: bit-exact round trips for every lossless format, type and
// channel count it stores; JPEG within a tolerance; typed errors for missing, truncated,
// garbage and hostile files (never a crash); atomic replacement.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "color/core/file_io.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"
#include "test_util.hpp"

namespace imgtool {
namespace {

namespace fs = std::filesystem;
using test::make_pattern;

struct Lossless {
    const char* ext;
    std::vector<SampleType> types;
    std::vector<int> channels;
};

// What each lossless format stores exactly (see FormatCapabilities).
const Lossless kLossless[] = {
    {"png", {SampleType::uint8, SampleType::uint16}, {1, 2, 3, 4}},
    {"tif", {SampleType::uint8, SampleType::uint16, SampleType::float32}, {1, 2, 3, 4}},
    {"exr", {SampleType::float32}, {1, 2, 3, 4}},
    {"ppm", {SampleType::uint8, SampleType::uint16}, {3}},  // imgtool's own PNM codec
    {"pgm", {SampleType::uint8, SampleType::uint16}, {1}},
    {"bmp", {SampleType::uint8}, {3, 4}},
    {"tga", {SampleType::uint8}, {3, 4}},
};

TEST(ImageIo, LosslessFormatsRoundTripBitExactly) {
    auto dir = test::scratch_dir();
    for (const Lossless& f : kLossless) {
        for (SampleType t : f.types) {
            for (int c : f.channels) {
                for (auto [w, h] : {std::pair{1, 1}, std::pair{37, 19}}) {
                    Image img = make_pattern(w, h, c, t, 11);
                    const std::string path = (dir / (std::string("rt.") + f.ext)).string();
                    Status st = write_image(path, img.view());
                    ASSERT_TRUE(st.ok()) << f.ext << ": " << st.error().describe();
                    auto back = read_image(path);
                    ASSERT_TRUE(back.ok()) << f.ext << ": " << back.error().describe();
                    EXPECT_EQ(back->type(), t) << f.ext;
                    EXPECT_EQ(back->channels(), c) << f.ext;
                    EXPECT_TRUE(same_pixels(img.view(), back->view()))
                        << f.ext << " " << to_string(t) << " " << c << "ch " << w << "x" << h;
                }
            }
        }
    }
}

TEST(ImageIo, FloatOutsideZeroOneSurvivesExrAndTiff) {
    auto dir = test::scratch_dir();
    auto img = Image::create(3, 1, 1, SampleType::float32);
    ASSERT_TRUE(img.ok());
    img->row_as<float>(0)[0] = -2.5f;
    img->row_as<float>(0)[1] = 1000.0f;
    img->row_as<float>(0)[2] = 1e-8f;
    for (const char* ext : {"exr", "tif"}) {
        const std::string path = (dir / (std::string("f.") + ext)).string();
        ASSERT_TRUE(write_image(path, img->view()).ok());
        auto back = read_image(path);
        ASSERT_TRUE(back.ok());
        EXPECT_TRUE(same_pixels(img->view(), back->view())) << ext;
    }
}

TEST(ImageIo, UnstorableTypesAreConvertedWithTheDocumentedRounding) {
    auto dir = test::scratch_dir();
    // float -> PNG is stored as uint16 (the deepest type PNG has), clamped.
    auto img = Image::create(4, 1, 1, SampleType::float32);
    ASSERT_TRUE(img.ok());
    const float v[] = {-1.0f, 0.25f, 0.5f, 2.0f};
    for (int x = 0; x < 4; ++x) img->row_as<float>(0)[x] = v[x];
    const std::string path = (dir / "f.png").string();
    ASSERT_TRUE(write_image(path, img->view()).ok());
    auto back = read_image(path);
    ASSERT_TRUE(back.ok());
    ASSERT_EQ(back->type(), SampleType::uint16);
    const double expected[] = {0, 16384, 32768, 65535};  // floor(v·65535 + 0.5)
    for (int x = 0; x < 4; ++x) EXPECT_EQ(test::sample_at(back->view(), x, 0, 0), expected[x]);
    // uint16 -> JPEG becomes uint8.
    Image u16 = make_pattern(8, 8, 3, SampleType::uint16);
    ASSERT_TRUE(write_image((dir / "a.jpg").string(), u16.view()).ok());
    auto j = read_image((dir / "a.jpg").string());
    ASSERT_TRUE(j.ok());
    EXPECT_EQ(j->type(), SampleType::uint8);
}

TEST(ImageIo, JpegIsCloseAndOddSizesWork) {
    auto dir = test::scratch_dir();
    for (auto [w, h] : {std::pair{1, 1}, std::pair{7, 9}, std::pair{33, 17}}) {
        // A smooth image: JPEG at q95 keeps it within a few levels.
        auto img = Image::create(w, h, 3, SampleType::uint8);
        ASSERT_TRUE(img.ok());
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c)
                    test::set_sample(img->view(), x, y, c, 60 + 4 * x + 3 * y + 20 * c);
        const std::string path = (dir / "a.jpg").string();
        ASSERT_TRUE(write_image(path, img->view()).ok());
        auto back = read_image(path);
        ASSERT_TRUE(back.ok());
        auto stats = error_stats(img->view(), back->view());
        ASSERT_TRUE(stats.ok());
        EXPECT_GT(stats->psnr_db, 35.0) << w << "x" << h;
    }
}

TEST(ImageIo, ColourSpaceTagSurvivesFormatsThatCarryMetadata) {
    auto dir = test::scratch_dir();
    Image img = make_pattern(4, 4, 3, SampleType::float32);
    img.set_color_space(ColorSpace::srgb);
    // OpenEXR would otherwise always say "Linear"; imgtool stores its own tag.
    for (const char* ext : {"exr", "png", "tif"}) {
        const std::string path = (dir / (std::string("t.") + ext)).string();
        ASSERT_TRUE(write_image(path, img.view()).ok());
        auto info = probe_image(path);
        ASSERT_TRUE(info.ok());
        EXPECT_EQ(info->color_space, ColorSpace::srgb) << ext;
    }
    img.set_color_space(ColorSpace::linear_srgb);
    ASSERT_TRUE(write_image((dir / "l.exr").string(), img.view()).ok());
    EXPECT_EQ(read_image((dir / "l.exr").string())->color_space(), ColorSpace::linear_srgb);
}

TEST(ImageIo, ProbeReportsTheHeader) {
    auto info = probe_image(test::repo_path("data/images/kodim01.png").string());
    ASSERT_TRUE(info.ok()) << info.error().describe();
    EXPECT_EQ(info->width, 768);
    EXPECT_EQ(info->height, 512);
    EXPECT_EQ(info->channels, 3);
    EXPECT_EQ(info->type, SampleType::uint8);
    EXPECT_EQ(info->format, "png");
    EXPECT_EQ(info->file_bytes, fs::file_size(test::repo_path("data/images/kodim01.png")));
}

TEST(ImageIo, ContentIsProbedWhenTheExtensionIsUnknown) {
    auto dir = test::scratch_dir();
    Image img = make_pattern(5, 4, 3, SampleType::uint8);
    ASSERT_TRUE(write_image((dir / "a.png").string(), img.view()).ok());
    fs::copy_file(dir / "a.png", dir / "noextension");
    auto back = read_image((dir / "noextension").string());
    ASSERT_TRUE(back.ok()) << back.error().describe();
    EXPECT_TRUE(same_pixels(img.view(), back->view()));
}

TEST(ImageIo, MissingAndUnsupportedAreTypedErrors) {
    auto dir = test::scratch_dir();
    auto missing = read_image((dir / "missing.png").string());
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().kind, ErrorKind::file_not_found);
    EXPECT_NE(missing.error().describe().find("missing.png"), std::string::npos);

    Image img = make_pattern(2, 2, 3, SampleType::uint8);
    Status st = write_image((dir / "out.xyz").string(), img.view());
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().kind, ErrorKind::unsupported_format);
    EXPECT_FALSE(fs::exists(dir / "out.xyz"));

    std::ofstream(dir / "text.xyz") << "just some text, not an image";
    auto text = read_image((dir / "text.xyz").string());
    ASSERT_FALSE(text.ok());
    EXPECT_EQ(text.error().kind, ErrorKind::unsupported_format);
}

TEST(ImageIo, EmptyGarbageAndTruncatedFilesGiveCorruptDataNeverACrash) {
    auto dir = test::scratch_dir();
    Image img = make_pattern(64, 48, 3, SampleType::uint8);
    std::mt19937 rng(42);
    for (const char* ext : {"png", "jpg", "tif", "exr", "ppm", "bmp", "hdr"}) {
        const bool float_format = std::string(ext) == "exr" || std::string(ext) == "hdr";
        Image src = float_format ? std::move(convert_type(img.view(), SampleType::float32).value())
                                 : img.clone();
        const fs::path good = dir / (std::string("good.") + ext);
        ASSERT_TRUE(write_image(good.string(), src.view()).ok()) << ext;
        auto bytes = *read_file_bytes(good.string());

        const fs::path bad = dir / (std::string("bad.") + ext);
        std::ofstream(bad, std::ios::trunc).close();  // empty
        auto empty = read_image(bad.string());
        ASSERT_FALSE(empty.ok()) << ext;
        EXPECT_EQ(empty.error().kind, ErrorKind::corrupt_data) << ext;

        for (double fraction : {0.02, 0.3, 0.7}) {
            std::size_t n = std::size_t(bytes.size() * fraction);
            ASSERT_TRUE(write_file_atomic(bad.string(), {bytes.data(), n}).ok());
            auto r = read_image(bad.string());
            ASSERT_FALSE(r.ok()) << ext << " truncated to " << n << " of " << bytes.size();
            EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data) << ext << " " << n;
            EXPECT_NE(r.error().describe().find("bad."), std::string::npos);
        }
        std::vector<std::uint8_t> garbage(bytes.size());
        for (auto& b : garbage) b = std::uint8_t(rng());
        ASSERT_TRUE(write_file_atomic(bad.string(), garbage).ok());
        auto g = read_image(bad.string());
        ASSERT_FALSE(g.ok()) << ext;
        EXPECT_EQ(g.error().kind, ErrorKind::corrupt_data) << ext;

        // Bit flips anywhere: either a typed error or an image of the declared size, never a
        // crash (ASan/UBSan builds check the "never" part).
        for (int trial = 0; trial < 20; ++trial) {
            auto flipped = bytes;
            for (int k = 0; k < 4; ++k) flipped[rng() % flipped.size()] ^= std::uint8_t(1u << (rng() % 8));
            auto r = decode_image(flipped, bad.string());
            if (r.ok()) {
                EXPECT_GT(r->width(), 0);
            } else {
                EXPECT_FALSE(r.error().message.empty());
            }
        }
    }
}

TEST(ImageIo, HostileHeaderDimensionsAreRefusedBeforeAllocation) {
    // A 15-byte PGM that claims 100000 × 100000 pixels.
    const std::string header = "P5\n100000 100000\n255\n";
    std::vector<std::uint8_t> bytes(header.begin(), header.end());
    bytes.resize(bytes.size() + 15, 0);
    auto r = decode_image(bytes, "hostile.pgm");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::limit_exceeded);
    EXPECT_NE(r.error().message.find("100000x100000"), std::string::npos);
    // A lower configured limit refuses an ordinary image too.
    Image img = make_pattern(20, 20, 1, SampleType::uint8);
    auto pgm = encode_image(img.view(), "x.pgm");
    ASSERT_TRUE(pgm.ok());
    ReadOptions small;
    small.limits.max_pixels = 399;
    EXPECT_EQ(decode_image(*pgm, "x.pgm", small).error().kind, ErrorKind::limit_exceeded);
    small.limits.max_pixels = 400;
    EXPECT_TRUE(decode_image(*pgm, "x.pgm", small).ok());
}

TEST(ImageIo, RefusesLayoutsAFormatCannotStore) {
    auto dir = test::scratch_dir();
    Image rgba = make_pattern(4, 4, 4, SampleType::uint8);
    Status st = write_image((dir / "a.jpg").string(), rgba.view());
    ASSERT_FALSE(st.ok());
    EXPECT_NE(st.error().message.find("alpha"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "a.jpg"));
    Image gray = make_pattern(4, 4, 1, SampleType::float32);
    EXPECT_FALSE(write_image((dir / "a.hdr").string(), gray.view()).ok());
}

TEST(ImageIo, FailedWriteKeepsTheExistingFile) {
    auto dir = test::scratch_dir();
    Image rgb = make_pattern(8, 8, 3, SampleType::uint8, 1);
    const std::string path = (dir / "keep.jpg").string();
    ASSERT_TRUE(write_image(path, rgb.view()).ok());
    auto before = *read_file_bytes(path);
    Image rgba = make_pattern(8, 8, 4, SampleType::uint8, 2);
    ASSERT_FALSE(write_image(path, rgba.view()).ok());
    EXPECT_EQ(*read_file_bytes(path), before);
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(ImageIo, EncodeAndDecodeInMemory) {
    Image img = make_pattern(9, 5, 3, SampleType::uint8);
    for (const char* name : {"x.png", "x.tif", "x.ppm", "pnm", "bmp"}) {
        auto bytes = encode_image(img.view(), name);
        ASSERT_TRUE(bytes.ok()) << name;
        auto back = decode_image(*bytes, name);
        ASSERT_TRUE(back.ok()) << name << ": " << back.error().describe();
        EXPECT_TRUE(same_pixels(img.view(), back->view())) << name;
    }
}

TEST(ImageIo, RegionViewsAreWrittenWithTheirStride) {
    auto dir = test::scratch_dir();
    Image img = make_pattern(20, 10, 3, SampleType::uint8);
    auto region = img.view().region(5, 2, 7, 3);
    ASSERT_TRUE(region.ok());
    ASSERT_TRUE(write_image((dir / "r.png").string(), *region).ok());
    auto back = read_image((dir / "r.png").string());
    ASSERT_TRUE(back.ok());
    EXPECT_TRUE(same_pixels(*region, back->view()));
}

}  // namespace
}  // namespace imgtool

namespace imgtool {
namespace {

// OpenEXR 3.1 would allocate a header attribute at its declared size before reading it; the
// pre-check refuses a size beyond the file (regression: fuzz_image_io found a 2 GB string in a
// 370-byte file).
TEST(ImageIo, ExrAttributeLargerThanTheFileIsRefusedBeforeOpenExrAllocates) {
    std::vector<std::uint8_t> exr = {0x76, 0x2f, 0x31, 0x01, 0x02, 0x00, 0x00, 0x00};
    for (char c : std::string("comments")) exr.push_back(std::uint8_t(c));
    exr.push_back(0);
    for (char c : std::string("string")) exr.push_back(std::uint8_t(c));
    exr.push_back(0);
    for (std::uint8_t b : {0x00, 0x00, 0x00, 0x78}) exr.push_back(b);  // 2 013 265 920 bytes
    exr.resize(exr.size() + 40, 'x');
    auto r = decode_image(exr, "bomb.exr");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().kind, ErrorKind::corrupt_data);
    EXPECT_NE(r.error().message.find("'comments'"), std::string::npos) << r.error().message;
    ASSERT_TRUE(r.error().offset.has_value());
    EXPECT_EQ(*r.error().offset, 17u);
    // A real EXR passes the check and reads.
    Image img = test::make_pattern(5, 3, 3, SampleType::float32);
    auto bytes = encode_image(img.view(), "x.exr");
    ASSERT_TRUE(bytes.ok());
    auto back = decode_image(*bytes, "x.exr");
    ASSERT_TRUE(back.ok()) << back.error().describe();
    EXPECT_TRUE(same_pixels(img.view(), back->view()));
}

}  // namespace
}  // namespace imgtool
