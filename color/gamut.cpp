#include "color/gamut.hpp"

#include <algorithm>
#include <cmath>

#include "color/lab.hpp"

namespace imgtool::color {

bool in_gamut(const Vec3& xyz, const RgbSpace& space, double tol) {
    const Vec3 l = space.from_xyz * xyz;
    for (double v : l)
        if (!(v >= -tol && v <= 1 + tol)) return false;
    return true;
}

double gamut_distance(const Vec3& xyz, const RgbSpace& space) {
    const Vec3 l = space.from_xyz * xyz;
    double outside = 0, inside = 1;
    for (double v : l) {
        outside = std::max({outside, -v, v - 1});
        inside = std::min({inside, v, 1 - v});
    }
    return outside > 0 ? outside : -inside;
}

Vec3 map_to_gamut(const Vec3& xyz, const RgbSpace& space, GamutMapping mapping) {
    if (in_gamut(xyz, space)) return xyz;
    if (mapping == GamutMapping::clip) {
        const Vec3 l = space.from_xyz * xyz;
        return space.to_xyz * Vec3{std::clamp(l[0], 0.0, 1.0), std::clamp(l[1], 0.0, 1.0),
                                   std::clamp(l[2], 0.0, 1.0)};
    }
    const Chromaticity white = space.primaries.white;
    const Vec3 lch = lab_to_lch(xyz_to_lab(xyz, white));
    if (lch[0] <= 0) return {0, 0, 0};
    if (lch[0] >= 100) return xy_to_xyz(white);
    // Bisection on chroma: C = 0 (the neutral axis at this L*) is always inside.
    double lo = 0, hi = lch[1];
    for (int i = 0; i < 60; ++i) {
        const double mid = (lo + hi) / 2;
        if (in_gamut(lab_to_xyz(lch_to_lab({lch[0], mid, lch[2]}), white), space, 0)) lo = mid;
        else hi = mid;
    }
    return lab_to_xyz(lch_to_lab({lch[0], lo, lch[2]}), white);
}

namespace {
double triangle(Chromaticity a, Chromaticity b, Chromaticity c) {
    return std::fabs((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y)) / 2;
}
}  // namespace

double gamut_area_xy(const RgbSpace& s) {
    return triangle(s.primaries.red, s.primaries.green, s.primaries.blue);
}

double gamut_area_uv(const RgbSpace& s) {
    return triangle(xy_to_uv(s.primaries.red), xy_to_uv(s.primaries.green),
                    xy_to_uv(s.primaries.blue));
}

PrinterModel PrinterModel::typical() {
    const RgbSpace& srgb = rgb_space(ColorSpace::srgb);
    auto from_srgb = [&](double r, double g, double b) {
        return srgb.to_xyz * Vec3{srgb_decode(r), srgb_decode(g), srgb_decode(b)};
    };
    PrinterModel p;
    p.primaries = {from_srgb(0.96, 0.96, 0.94),   // paper
                   from_srgb(0.00, 0.62, 0.88),   // cyan
                   from_srgb(0.89, 0.00, 0.49),   // magenta
                   from_srgb(1.00, 0.93, 0.00),   // yellow
                   from_srgb(0.17, 0.18, 0.55),   // cyan + magenta (blue)
                   from_srgb(0.00, 0.58, 0.27),   // cyan + yellow (green)
                   from_srgb(0.89, 0.11, 0.14),   // magenta + yellow (red)
                   from_srgb(0.14, 0.12, 0.13)};  // all three
    p.dot_gain = 0.15;
    return p;
}

Vec3 printer_xyz(const PrinterModel& p, double c, double m, double y) {
    auto gain = [&](double t) {
        t = std::clamp(t, 0.0, 1.0);
        return std::clamp(t + 4 * p.dot_gain * t * (1 - t), 0.0, 1.0);
    };
    c = gain(c), m = gain(m), y = gain(y);
    // Demichel weights of paper, C, M, Y, CM, CY, MY, CMY.
    const double w[8] = {(1 - c) * (1 - m) * (1 - y), c * (1 - m) * (1 - y),
                         (1 - c) * m * (1 - y),       (1 - c) * (1 - m) * y,
                         c * m * (1 - y),             c * (1 - m) * y,
                         (1 - c) * m * y,             c * m * y};
    Vec3 out{0, 0, 0};
    for (int i = 0; i < 8; ++i)
        for (int k = 0; k < 3; ++k) out[std::size_t(k)] += w[i] * p.primaries[std::size_t(i)][std::size_t(k)];
    return out;
}

std::vector<Chromaticity> printer_gamut_xy(const PrinterModel& printer) {
    std::vector<Chromaticity> pts;
    constexpr int n = 32;
    for (int face = 0; face < 6; ++face)
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
                double v[3];
                const int axis = face % 3;
                v[axis] = face < 3 ? 0.0 : 1.0;
                v[(axis + 1) % 3] = double(i) / n;
                v[(axis + 2) % 3] = double(j) / n;
                pts.push_back(xyz_to_xy(printer_xyz(printer, v[0], v[1], v[2])));
            }
    // Andrew's monotone chain convex hull, counter-clockwise.
    std::sort(pts.begin(), pts.end(), [](Chromaticity a, Chromaticity b) {
        return a.x < b.x || (a.x == b.x && a.y < b.y);
    });
    auto cross = [](Chromaticity o, Chromaticity a, Chromaticity b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    std::vector<Chromaticity> hull(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
        hull[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
        hull[k++] = pts[i - 1];
    }
    hull.resize(k - 1);
    return hull;
}

double polygon_area(const std::vector<Chromaticity>& polygon, bool uv) {
    double a = 0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        Chromaticity p = polygon[i], q = polygon[(i + 1) % polygon.size()];
        if (uv) p = xy_to_uv(p), q = xy_to_uv(q);
        a += p.x * q.y - q.x * p.y;
    }
    return std::fabs(a) / 2;
}

}  // namespace imgtool::color
