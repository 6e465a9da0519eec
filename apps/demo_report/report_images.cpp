#include "apps/demo_report/report_images.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "apps/pipeline/error_map.hpp"

namespace imgtool::cli::demo_page {

Result<Image> crop(ConstImageView image, int cx, int cy, int w, int h) {
    w = std::min(w, image.width());
    h = std::min(h, image.height());
    const int x = std::clamp(cx - w / 2, 0, image.width() - w);
    const int y = std::clamp(cy - h / 2, 0, image.height() - h);
    auto region = image.region(x, y, w, h);
    if (!region) return region.error();
    return Image::copy_of(*region);
}

std::pair<int, int> worst_window_centre(ConstImageView delta_e, int w, int h) {
    const int W = delta_e.width(), H = delta_e.height();
    if (W == 0 || H == 0) return {0, 0};
    w = std::min(w, W);
    h = std::min(h, H);
    // Summed-area table (Crow 1984): the sum over any window in four lookups.
    std::vector<double> sat(std::size_t(W + 1) * (H + 1), 0.0);
    for (int y = 0; y < H; ++y) {
        const float* row = delta_e.row_as<float>(y);
        double run = 0;
        for (int x = 0; x < W; ++x) {
            run += std::isfinite(row[x]) ? row[x] : 0.0;
            sat[std::size_t(y + 1) * (W + 1) + x + 1] = sat[std::size_t(y) * (W + 1) + x + 1] + run;
        }
    }
    auto at = [&](int x, int y) { return sat[std::size_t(y) * (W + 1) + x]; };
    double best = -1;
    int bx = 0, by = 0;
    // Windows on a grid of a quarter window: enough to find the region, cheap.
    const int sx = std::max(1, w / 4), sy = std::max(1, h / 4);
    for (int y = 0; y + h <= H; y += sy) {
        for (int x = 0; x + w <= W; x += sx) {
            const double s = at(x + w, y + h) - at(x, y + h) - at(x + w, y) + at(x, y);
            if (s > best) best = s, bx = x, by = y;
        }
    }
    return {bx + w / 2, by + h / 2};
}

Result<Image> reduced_error_map(ConstImageView delta_e, int max_width) {
    const int k = std::max(1, (delta_e.width() + max_width - 1) / std::max(1, max_width));
    const int w = (delta_e.width() + k - 1) / k, h = (delta_e.height() + k - 1) / k;
    auto pooled = Image::create(w, h, 1, SampleType::float32);
    if (!pooled) return pooled.error();
    for (int y = 0; y < h; ++y) {
        float* out = pooled->row_as<float>(y);
        for (int x = 0; x < w; ++x) {
            float m = 0;
            for (int yy = y * k; yy < std::min(delta_e.height(), (y + 1) * k); ++yy) {
                const float* row = delta_e.row_as<float>(yy);
                for (int xx = x * k; xx < std::min(delta_e.width(), (x + 1) * k); ++xx)
                    m = std::isnan(row[xx]) ? row[xx] : std::max(m, row[xx]);
            }
            out[x] = m;
        }
    }
    return pipeline::error_heat_image(pooled->view());
}

}  // namespace imgtool::cli::demo_page
