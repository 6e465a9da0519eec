#include "quantize_test_util.hpp"

#include <gtest/gtest.h>

#include <random>

#include "color/core/image_io.hpp"
#include "test_util.hpp"

namespace imgtool::quantize::test {

Image image_of_colors(int width, int height, int channels, const std::vector<Rgba8>& colors,
                      std::uint32_t seed) {
    Image img = imgtool::test::make_image(width, height, channels, SampleType::uint8);
    std::mt19937 rng(seed);
    std::size_t next = 0;
    for (int y = 0; y < height; ++y) {
        auto* p = img.row_as<std::uint8_t>(y);
        for (int x = 0; x < width; ++x, p += channels) {
            // Every colour appears at least once (first pass in order), then at random.
            const Rgba8 c = next < colors.size() ? colors[next++] : colors[rng() % colors.size()];
            p[0] = c.r;
            p[1] = c.g;
            p[2] = c.b;
            if (channels == 4) p[3] = c.a;
        }
    }
    return img;
}

std::vector<Rgba8> random_colors(int n, bool alpha, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::set<std::uint32_t> seen;
    std::vector<Rgba8> out;
    while (int(out.size()) < n) {
        const std::uint32_t r = rng();
        Rgba8 c{std::uint8_t(r), std::uint8_t(r >> 8), std::uint8_t(r >> 16),
                alpha ? std::uint8_t(r >> 24) : std::uint8_t(255)};
        if (seen.insert(pack_key(c)).second) out.push_back(c);
    }
    return out;
}

std::set<std::uint32_t> colors_of(ConstImageView v) {
    std::set<std::uint32_t> s;
    for (int y = 0; y < v.height(); ++y) {
        const auto* p = v.row_as<std::uint8_t>(y);
        for (int x = 0; x < v.width(); ++x, p += v.channels()) {
            s.insert(pack_key({p[0], p[1], p[2], v.channels() == 4 ? p[3] : std::uint8_t(255)}));
        }
    }
    return s;
}

Image kodak_crop(const char* name, int width, int height) {
    auto img = read_image(imgtool::test::repo_path(std::string("data/images/") + name).string());
    EXPECT_TRUE(img.ok()) << (img.ok() ? "" : img.error().describe());
    if (!img) return imgtool::test::make_image(width, height, 3, SampleType::uint8);
    auto crop = img->view().region(0, 0, width, height);
    EXPECT_TRUE(crop.ok());
    return std::move(Image::copy_of(*crop).value());
}

}  // namespace imgtool::quantize::test
