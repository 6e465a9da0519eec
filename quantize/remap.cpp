#include "quantize/remap.hpp"

#include <cmath>
#include <limits>

#include "quantize/dither.hpp"
#include "quantize/palette_search.hpp"

namespace imgtool::quantize {

std::vector<int> bayer_matrix(int n) {
    // M_2n(x, y) = 4 M_n(x mod n, y mod n) + D(⌊x/n⌋, ⌊y/n⌋), D = [[0, 2], [3, 1]] (rows y).
    constexpr int kD[2][2] = {{0, 2}, {3, 1}};
    std::vector<int> m(std::size_t(n) * std::size_t(n), 0);
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            int v = 0;
            for (int half = 1; half < n; half *= 2) {
                v = 4 * v + kD[(y / half) % 2][(x / half) % 2];
            }
            m[std::size_t(y * n + x)] = v;
        }
    }
    return m;
}

float palette_spread(const Palette& palette) {
    const auto& e = palette.entries;
    if (e.size() < 2) return 0;
    double total = 0;
    for (std::size_t i = 0; i < e.size(); ++i) {
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t j = 0; j < e.size(); ++j) {
            if (i == j) continue;
            const double dr = e[i].r - e[j].r, dg = e[i].g - e[j].g, db = e[i].b - e[j].b;
            best = std::min(best, dr * dr + dg * dg + db * db);
        }
        total += std::sqrt(best);
    }
    return float(total / double(e.size()) / std::sqrt(3.0));
}

namespace {

struct PalettePicker {
    ColorMapper mapper;
    const Palette* palette;
    std::uint32_t pick(Rgba8 c) { return std::uint32_t(mapper.map(c)); }
    Rgba8 colour(std::uint32_t code) const { return palette->entries[code]; }
};

struct IndexSink {
    std::uint8_t* out;
    void put(std::size_t i, std::uint32_t code) { out[i] = std::uint8_t(code); }
};

}  // namespace

Result<IndexedImage> remap(ConstImageView src, const Palette& palette, Space space,
                           Dither dither, int threads) {
    if (src.type() != SampleType::uint8 || (src.channels() != 3 && src.channels() != 4)) {
        return make_error(ErrorKind::invalid_argument, "remap needs an 8-bit RGB or RGBA image");
    }
    if (palette.entries.empty() || palette.size() > kMaxPaletteSize) {
        return make_error(ErrorKind::invalid_argument,
                          "a palette needs 1 to 256 entries, not " + std::to_string(palette.size()));
    }
    const SpaceMap map(space, src.channels() == 4);
    std::vector<Point> points;
    for (const Rgba8& c : palette.entries) points.push_back(map.to_point(c));
    const PaletteSearch search(std::move(points));
    IndexedImage out;
    out.width = src.width();
    out.height = src.height();
    out.palette = palette;
    out.indices.assign(src.pixel_count(), 0);
    const float s = palette_spread(palette);
    const PalettePicker picker{ColorMapper(search, map), &out.palette};
    IndexSink sink{out.indices.data()};
    dither_image(src, dither, {s, s, s}, picker, sink, threads);
    return out;
}

}  // namespace imgtool::quantize
