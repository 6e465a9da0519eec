// Helpers shared by the color tests.
#include "test_util.hpp"

#include <gtest/gtest.h>

namespace imgtool::test {

namespace {
std::uint32_t hash(std::uint32_t x) {  // lowbias32 integer hash
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}
}  // namespace

Image make_pattern(int width, int height, int channels, SampleType type, std::uint32_t seed) {
    Image img = std::move(Image::create(width, height, channels, type).value());
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            for (int c = 0; c < channels; ++c) {
                std::uint32_t h = hash(seed * 0x9e3779b9U ^ hash(x + 7919U * (y + 104729U * c)));
                // A smooth gradient plus noise, so images look like images and cover the range.
                double g = (double(x) / std::max(1, width - 1) + double(y) / std::max(1, height - 1)) / 2;
                double v = 0.7 * g + 0.3 * (h / 4294967295.0);
                set_sample(img.view(), x, y, c, v * sample_peak(type));
            }
        }
    }
    return img;
}

Image make_image(int width, int height, int channels, SampleType type) {
    auto r = Image::create(width, height, channels, type);
    EXPECT_TRUE(r.ok());
    return std::move(r).value();
}

std::filesystem::path scratch_dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (char& ch : name) {
        if (ch == '/') ch = '_';
    }
    std::filesystem::path dir = std::filesystem::path(IMGTOOL_TEST_TMP) / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::filesystem::path repo_path(const std::string& relative) {
    return std::filesystem::path(IMGTOOL_SOURCE_DIR) / relative;
}

double sample_at(ConstImageView v, int x, int y, int c) {
    std::size_t i = std::size_t(x) * v.channels() + c;
    switch (v.type()) {
        case SampleType::uint8: return v.row_as<std::uint8_t>(y)[i];
        case SampleType::uint16: return v.row_as<std::uint16_t>(y)[i];
        case SampleType::float32: return v.row_as<float>(y)[i];
    }
    return 0;
}

void set_sample(ImageView v, int x, int y, int c, double value) {
    std::size_t i = std::size_t(x) * v.channels() + c;
    switch (v.type()) {
        case SampleType::uint8:
            v.row_as<std::uint8_t>(y)[i] = static_cast<std::uint8_t>(std::clamp(std::floor(value + 0.5), 0.0, 255.0));
            break;
        case SampleType::uint16:
            v.row_as<std::uint16_t>(y)[i] = static_cast<std::uint16_t>(std::clamp(std::floor(value + 0.5), 0.0, 65535.0));
            break;
        case SampleType::float32:
            v.row_as<float>(y)[i] = static_cast<float>(value);
            break;
    }
}

}  // namespace imgtool::test
