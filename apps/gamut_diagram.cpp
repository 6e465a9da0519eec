#include "apps/gamut_diagram.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "apps/label_font.hpp"
#include "color/rgb_space.hpp"
#include "color/spectral.hpp"

namespace imgtool::cli {
namespace {

using Rgb = std::array<float, 3>;  // linear-light sRGB in [0, 1] for blending

class Canvas {
public:
    explicit Canvas(int size) : w_(size), h_(size), px_(std::size_t(size) * std::size_t(size), Rgb{1, 1, 1}) {}
    int width() const { return w_; }
    int height() const { return h_; }
    Rgb& at(int x, int y) { return px_[std::size_t(y) * std::size_t(w_) + std::size_t(x)]; }
    void blend(int x, int y, Rgb c, float a) {
        if (x < 0 || y < 0 || x >= w_ || y >= h_ || a <= 0) return;
        Rgb& p = at(x, y);
        for (int k = 0; k < 3; ++k) p[std::size_t(k)] += (c[std::size_t(k)] - p[std::size_t(k)]) * std::min(a, 1.0f);
    }
    // Anti-aliased segment of width `w`: coverage from the distance to the segment.
    void line(double x0, double y0, double x1, double y1, double w, Rgb c) {
        const int xa = int(std::floor(std::min(x0, x1) - w)), xb = int(std::ceil(std::max(x0, x1) + w));
        const int ya = int(std::floor(std::min(y0, y1) - w)), yb = int(std::ceil(std::max(y0, y1) + w));
        const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
        for (int y = std::max(ya, 0); y <= std::min(yb, h_ - 1); ++y)
            for (int x = std::max(xa, 0); x <= std::min(xb, w_ - 1); ++x) {
                double t = len2 > 0 ? ((x - x0) * dx + (y - y0) * dy) / len2 : 0;
                t = std::clamp(t, 0.0, 1.0);
                const double d = std::hypot(x - (x0 + t * dx), y - (y0 + t * dy));
                blend(x, y, c, float(std::clamp(w / 2 + 0.5 - d, 0.0, 1.0)));
            }
    }
    void dot(double x, double y, double r, Rgb c) { line(x, y, x, y, 2 * r, c); }
    // Labels in the 5×7 font of apps/label_font.hpp, in capitals.
    void text(int x, int y, const std::string& s, Rgb c, int scale = 2) {
        font::for_each_text_pixel(s, scale, /*uppercase=*/true,
                                  [&](int dx, int dy) { blend(x + dx, y + dy, c, 1); });
    }
    Image to_image() const {
        auto img = Image::create(w_, h_, 3, SampleType::uint8, ColorSpace::srgb);
        Image out = std::move(*img);
        for (int y = 0; y < h_; ++y) {
            std::uint8_t* row = reinterpret_cast<std::uint8_t*>(out.view().row(y));
            for (int x = 0; x < w_; ++x)
                for (int k = 0; k < 3; ++k) {
                    const double v = color::srgb_encode(double(px_[std::size_t(y) * std::size_t(w_) + std::size_t(x)][std::size_t(k)]));
                    row[3 * x + k] = std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255));
                }
        }
        return out;
    }

private:
    int w_, h_;
    std::vector<Rgb> px_;
};

constexpr double kXMax = 0.8, kYMax = 0.9;

struct Frame {
    double left, top, right, bottom;
    double px(double x) const { return left + x / kXMax * (right - left); }
    double py(double y) const { return bottom - y / kYMax * (bottom - top); }
};

// Even-odd point-in-polygon, for filling the locus.
bool inside(const std::vector<color::Chromaticity>& poly, double x, double y) {
    bool in = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        if ((poly[i].y > y) != (poly[j].y > y) &&
            x < (poly[j].x - poly[i].x) * (y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
            in = !in;
    }
    return in;
}

constexpr Rgb kPalette[] = {{0.0f, 0.0f, 0.0f},    {0.8f, 0.05f, 0.0f}, {0.0f, 0.15f, 0.8f},
                            {0.0f, 0.45f, 0.05f}, {0.55f, 0.0f, 0.6f}, {0.7f, 0.35f, 0.0f},
                            {0.0f, 0.45f, 0.5f},  {0.35f, 0.35f, 0.35f}};

}  // namespace

Image draw_chromaticity_diagram(int size, const std::vector<DiagramOutline>& outlines,
                                const DiagramPoints& points) {
    Canvas cv(size);
    const double m = size * 0.08;
    const Frame f{m, size * 0.03, size - size * 0.03, size - m};

    // The locus 380..700 nm (beyond 700 the chromaticity barely moves) closed by the purple line.
    std::vector<color::Chromaticity> locus;
    for (double nm = 380; nm <= 700; nm += 1) locus.push_back(color::spectral_chromaticity(nm));
    const color::RgbSpace& srgb = color::rgb_space(ColorSpace::srgb);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const double cx = (x + 0.5 - f.left) / (f.right - f.left) * kXMax;
            const double cy = (f.bottom - (y + 0.5)) / (f.bottom - f.top) * kYMax;
            if (cx < 0 || cy <= 0 || !inside(locus, cx, cy)) continue;
            // Linear sRGB of the chromaticity, negative parts clipped, scaled to max 1 and
            // lightened toward white so that outlines stay visible.
            color::Vec3 l = srgb.from_xyz * color::xy_to_xyz({cx, cy});
            for (double& v : l) v = std::max(v, 0.0);
            const double mx = std::max({l[0], l[1], l[2]});
            Rgb c;
            for (int k = 0; k < 3; ++k) c[std::size_t(k)] = float(0.35 + 0.65 * l[std::size_t(k)] / mx);
            cv.at(x, y) = c;
        }
    // Grid and labels every 0.1.
    const Rgb grid{0.75f, 0.75f, 0.75f}, ink{0.1f, 0.1f, 0.1f};
    const int scale = std::max(1, size / 450);
    for (int i = 0; i <= 8; ++i) {
        const double x = f.px(i / 10.0);
        cv.line(x, f.top, x, f.bottom, 1, grid);
        char buf[8];
        std::snprintf(buf, sizeof buf, "%.1f", i / 10.0);
        cv.text(int(x) - 9 * scale, int(f.bottom) + 6 * scale, buf, ink, scale);
    }
    for (int i = 0; i <= 9; ++i) {
        const double y = f.py(i / 10.0);
        cv.line(f.left, y, f.right, y, 1, grid);
        char buf[8];
        std::snprintf(buf, sizeof buf, "%.1f", i / 10.0);
        cv.text(int(f.left) - 20 * scale, int(y) - 3 * scale, buf, ink, scale);
    }
    cv.text(int(f.right) - 8 * scale, int(f.bottom) - 10 * scale, "X", ink, scale);
    cv.text(int(f.left) + 4 * scale, int(f.top) + 2 * scale, "Y", ink, scale);
    // The locus outline with wavelength marks.
    for (std::size_t i = 0; i < locus.size(); ++i) {
        const auto& a = locus[i];
        const auto& b = locus[(i + 1) % locus.size()];
        cv.line(f.px(a.x), f.py(a.y), f.px(b.x), f.py(b.y), 2, ink);
    }
    for (int nm : {460, 480, 490, 500, 510, 520, 540, 560, 580, 600, 620}) {
        const auto c = color::spectral_chromaticity(nm);
        const double x = f.px(c.x), y = f.py(c.y);
        cv.dot(x, y, 2.5, ink);
        const bool left_side = c.x < 0.2;
        cv.text(int(x) + (left_side ? -22 * scale : 6 * scale), int(y) - 3 * scale,
                std::to_string(nm), ink, scale);
    }
    // The scatter first, so that outlines stay on top.
    const double r = std::max(0.8, size / 900.0);
    for (const auto& p : points.inside) cv.dot(f.px(p.x), f.py(p.y), r, {0.05f, 0.05f, 0.05f});
    for (const auto& p : points.outside) cv.dot(f.px(p.x), f.py(p.y), r, {1.0f, 0.0f, 0.6f});
    // Outlines, white points and a legend.
    for (std::size_t i = 0; i < outlines.size(); ++i) {
        const Rgb c = kPalette[i % std::size(kPalette)];
        const auto& poly = outlines[i].polygon;
        for (std::size_t k = 0; k < poly.size(); ++k) {
            const auto& a = poly[k];
            const auto& b = poly[(k + 1) % poly.size()];
            cv.line(f.px(a.x), f.py(a.y), f.px(b.x), f.py(b.y), 2.5, c);
        }
        if (outlines[i].white) {
            const double x = f.px(outlines[i].white->x), y = f.py(outlines[i].white->y);
            cv.line(x - 6, y, x + 6, y, 2, c);
            cv.line(x, y - 6, x, y + 6, 2, c);
        }
        const int ly = int(f.top) + int(i) * 12 * scale + 8 * scale;
        const int lx = int(f.px(0.48));
        cv.line(lx, ly + 3 * scale, lx + 20 * scale, ly + 3 * scale, 3, c);
        cv.text(lx + 26 * scale, ly, outlines[i].label, c, scale);
    }
    return cv.to_image();
}

}  // namespace imgtool::cli
