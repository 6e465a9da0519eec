// The ΔE00 heat image and its legend (see error_map.hpp).
#include "apps/pipeline/error_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "apps/label_font.hpp"

namespace imgtool::pipeline {

namespace font = cli::font;

std::array<std::uint8_t, 3> ramp_color(double delta_e) {
    if (!(delta_e < kErrorRamp.back().delta_e)) return kErrorRamp.back().rgb;  // also NaN
    if (!(delta_e > 0)) return kErrorRamp.front().rgb;
    std::size_t i = 1;
    while (delta_e > kErrorRamp[i].delta_e) ++i;
    const RampStop& a = kErrorRamp[i - 1];
    const RampStop& b = kErrorRamp[i];
    const double t = (delta_e - a.delta_e) / (b.delta_e - a.delta_e);
    std::array<std::uint8_t, 3> c{};
    for (std::size_t k = 0; k < 3; ++k)
        c[k] = std::uint8_t(std::lround(a.rgb[k] + t * (double(b.rgb[k]) - double(a.rgb[k]))));
    return c;
}

Result<Image> error_heat_image(ConstImageView map) {
    if (map.channels() != 1 || map.type() != SampleType::float32)
        return make_error(ErrorKind::invalid_argument, "the ΔE00 map must be one float channel");
    auto img = Image::create(map.width(), map.height(), 3, SampleType::uint8, ColorSpace::srgb);
    if (!img) return img.error();
    for (int y = 0; y < map.height(); ++y) {
        const float* in = map.row_as<float>(y);
        std::uint8_t* out = img->row_as<std::uint8_t>(y);
        for (int x = 0; x < map.width(); ++x) {
            const auto c = ramp_color(in[x]);
            out[3 * x] = c[0];
            out[3 * x + 1] = c[1];
            out[3 * x + 2] = c[2];
        }
    }
    return img;
}

Result<Image> error_ramp_legend() {
    constexpr int kSegment = 64, kMargin = 16, kBarTop = 16, kBarHeight = 20;
    constexpr int segments = int(kErrorRamp.size()) - 1;
    const int width = 2 * kMargin + segments * kSegment;
    const int height = kBarTop + kBarHeight + 18;
    auto img = Image::create(width, height, 3, SampleType::uint8, ColorSpace::srgb);
    if (!img) return img.error();
    for (int y = 0; y < height; ++y) {
        std::uint8_t* row = img->row_as<std::uint8_t>(y);
        for (int x = 0; x < width; ++x) {
            std::array<std::uint8_t, 3> c{40, 40, 40};
            if (y >= kBarTop && y < kBarTop + kBarHeight && x >= kMargin && x < width - kMargin) {
                // Equal width per stop interval: the bar is logarithmic like the ramp's stops.
                const double pos = double(x - kMargin) / kSegment;
                const int i = std::min(int(pos), segments - 1);
                const double lo = kErrorRamp[std::size_t(i)].delta_e,
                             hi = kErrorRamp[std::size_t(i) + 1].delta_e;
                c = ramp_color(lo + (pos - i) * (hi - lo));
            }
            for (int k = 0; k < 3; ++k) row[3 * x + k] = c[std::size_t(k)];
        }
    }
    font::LabelStyle style;
    style.box = false;
    font::draw_label(img->view(), kMargin, 4, "dE00 per pixel (CIEDE2000)", style);
    for (int i = 0; i <= segments; ++i) {
        std::string label = std::to_string(int(kErrorRamp[std::size_t(i)].delta_e));
        if (i == segments) label += "+";
        const int x = kMargin + i * kSegment - font::text_width(label) / 2;
        font::draw_label(img->view(), x, kBarTop + kBarHeight + 4, label, style);
    }
    return img;
}

}  // namespace imgtool::pipeline
