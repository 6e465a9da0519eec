#include "quantize/histogram.hpp"

#include <array>

namespace imgtool::quantize {

std::vector<std::uint32_t> pixel_keys(ConstImageView v) {
    std::vector<std::uint32_t> keys(v.pixel_count());
    const int ch = v.channels();
    std::size_t i = 0;
    for (int y = 0; y < v.height(); ++y) {
        const auto* p = v.row_as<std::uint8_t>(y);
        if (ch == 4) {
            for (int x = 0; x < v.width(); ++x, p += 4)
                keys[i++] = pack_key({p[0], p[1], p[2], p[3]});
        } else {
            for (int x = 0; x < v.width(); ++x, p += 3)
                keys[i++] = pack_key({p[0], p[1], p[2], 255});
        }
    }
    return keys;
}

ColorHistogram histogram_of_keys(std::vector<std::uint32_t> keys, bool has_alpha) {
    ColorHistogram h;
    h.has_alpha = has_alpha;
    h.pixels = keys.size();
    if (keys.empty()) return h;
    // One counting pass finds which of the four bytes vary; constant bytes need no pass.
    std::array<std::array<std::uint32_t, 256>, 4> count{};
    for (std::uint32_t k : keys)
        for (int b = 0; b < 4; ++b) ++count[b][(k >> (8 * b)) & 0xff];
    std::vector<std::uint32_t> tmp(keys.size());
    for (int b = 0; b < 4; ++b) {
        if (count[b][(keys[0] >> (8 * b)) & 0xff] == keys.size()) continue;
        std::array<std::uint32_t, 256> offset{};
        std::uint32_t sum = 0;
        for (int v = 0; v < 256; ++v) {
            offset[v] = sum;
            sum += count[b][v];
        }
        for (std::uint32_t k : keys) tmp[offset[(k >> (8 * b)) & 0xff]++] = k;
        keys.swap(tmp);
    }
    for (std::size_t i = 0; i < keys.size();) {
        std::size_t j = i + 1;
        while (j < keys.size() && keys[j] == keys[i]) ++j;
        h.keys.push_back(keys[i]);
        h.counts.push_back(std::uint32_t(j - i));
        i = j;
    }
    return h;
}

ColorHistogram build_histogram(ConstImageView rgb8) {
    return histogram_of_keys(pixel_keys(rgb8), rgb8.channels() == 4);
}

}  // namespace imgtool::quantize
