// Mip-map pyramid construction (see mipmap.hpp for the level sizes and the filter).
#include "render/scene/mipmap.hpp"

#include <algorithm>
#include <cstddef>
#include <utility>

namespace imgtool::render {

namespace {

// The taps of one axis shrinking from n to m texels: output k reads source texels first..first+
// weights.size()−1. In units of 1/m texel the source texel s covers [s·m, (s+1)·m) and output k
// covers [k·n, (k+1)·n), so the overlaps are integers and each weight is overlap / n exactly
// (as exactly as a double holds a ratio of small integers).
struct Taps {
    int first = 0;
    std::vector<double> weights;
};

std::vector<Taps> axis_taps(int n, int m) {
    std::vector<Taps> taps(static_cast<std::size_t>(m));
    for (int k = 0; k < m; ++k) {
        const long long lo = (long long)k * n, hi = (long long)(k + 1) * n;
        Taps& t = taps[std::size_t(k)];
        t.first = int(lo / m);
        for (long long s = t.first; s * m < hi && s < n; ++s) {
            const long long overlap = std::min(hi, (s + 1) * m) - std::max(lo, s * m);
            if (overlap > 0) t.weights.push_back(double(overlap) / double(n));
        }
    }
    return taps;
}

}  // namespace

int mip_level_count(int width, int height) {
    int n = std::max(width, height), levels = 1;
    while (n > 1) {
        n /= 2;
        ++levels;
    }
    return levels;
}

TextureLevel downsample_level(const TextureLevel& src) {
    TextureLevel dst;
    dst.width = std::max(1, src.width / 2);
    dst.height = std::max(1, src.height / 2);
    dst.rgba.assign(std::size_t(dst.width) * std::size_t(dst.height) * 4, 0.0f);
    const std::vector<Taps> tx = axis_taps(src.width, dst.width);
    const std::vector<Taps> ty = axis_taps(src.height, dst.height);
    for (int j = 0; j < dst.height; ++j) {
        const Taps& row = ty[std::size_t(j)];
        for (int i = 0; i < dst.width; ++i) {
            const Taps& col = tx[std::size_t(i)];
            double sum[4] = {0, 0, 0, 0};
            for (std::size_t b = 0; b < row.weights.size(); ++b) {
                const std::size_t sy = std::size_t(row.first) + b;
                for (std::size_t a = 0; a < col.weights.size(); ++a) {
                    const std::size_t sx = std::size_t(col.first) + a;
                    const double w = row.weights[b] * col.weights[a];
                    const float* p = &src.rgba[4 * (sy * std::size_t(src.width) + sx)];
                    for (int c = 0; c < 4; ++c) sum[c] += w * p[c];
                }
            }
            float* q = &dst.rgba[4 * (std::size_t(j) * std::size_t(dst.width) + std::size_t(i))];
            for (int c = 0; c < 4; ++c) q[c] = float(sum[c]);
        }
    }
    return dst;
}

std::vector<TextureLevel> build_mip_pyramid(TextureLevel base) {
    std::vector<TextureLevel> levels;
    levels.reserve(std::size_t(mip_level_count(base.width, base.height)));
    levels.push_back(std::move(base));
    while (levels.back().width > 1 || levels.back().height > 1)
        levels.push_back(downsample_level(levels.back()));
    return levels;
}

}  // namespace imgtool::render
