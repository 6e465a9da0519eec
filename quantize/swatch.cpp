#include "quantize/swatch.hpp"

#include <algorithm>

namespace imgtool::quantize {

Result<Image> palette_swatch(const Palette& palette, int cell, int columns) {
    const int n = palette.size();
    if (n < 1) return make_error(ErrorKind::invalid_argument, "the palette is empty");
    if (cell < 1 || columns < 1)
        return make_error(ErrorKind::invalid_argument, "swatch cells and columns must be >= 1");
    const int cols = std::min(columns, n);
    const int rows = (n + cols - 1) / cols;
    const int ch = palette.has_alpha ? 4 : 3;
    auto img = Image::create(cols * cell, rows * cell, ch, SampleType::uint8, ColorSpace::srgb);
    if (!img) return img.error();
    for (int i = 0; i < n; ++i) {
        const Rgba8 c = palette.entries[std::size_t(i)];
        const int x0 = (i % cols) * cell, y0 = (i / cols) * cell;
        for (int y = y0; y < y0 + cell; ++y) {
            auto* p = img->row_as<std::uint8_t>(y) + std::size_t(x0) * std::size_t(ch);
            for (int x = 0; x < cell; ++x, p += ch) {
                p[0] = c.r;
                p[1] = c.g;
                p[2] = c.b;
                if (ch == 4) p[3] = c.a;
            }
        }
    }
    return std::move(*img);
}

}  // namespace imgtool::quantize
