// Bjøntegaard delta rate and the SVG rate-distortion plot; see rd_curves.hpp.
#include "apps/bench/rd_curves.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace imgtool::bench {

namespace {

// Least-squares cubic y = c0 + c1 x + c2 x² + c3 x³ by the normal equations (Gaussian
// elimination with partial pivoting on the 4×4 system).
std::optional<std::array<double, 4>> fit_cubic(const std::vector<double>& x, const std::vector<double>& y) {
    double a[4][5] = {};
    for (std::size_t i = 0; i < x.size(); ++i) {
        double p[7];
        p[0] = 1;
        for (int k = 1; k < 7; ++k) p[k] = p[k - 1] * x[i];
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) a[r][c] += p[r + c];
            a[r][4] += p[r] * y[i];
        }
    }
    for (int col = 0; col < 4; ++col) {
        int piv = col;
        for (int r = col + 1; r < 4; ++r) {
            if (std::abs(a[r][col]) > std::abs(a[piv][col])) piv = r;
        }
        if (std::abs(a[piv][col]) < 1e-300) return std::nullopt;
        std::swap(a[piv], a[col]);
        for (int r = 0; r < 4; ++r) {
            if (r == col) continue;
            const double f = a[r][col] / a[col][col];
            for (int c = col; c < 5; ++c) a[r][c] -= f * a[col][c];
        }
    }
    std::array<double, 4> c{};
    for (int i = 0; i < 4; ++i) c[i] = a[i][4] / a[i][i];
    return c;
}

double integral(const std::array<double, 4>& c, double lo, double hi) {
    auto F = [&](double x) { return c[0] * x + c[1] * x * x / 2 + c[2] * x * x * x / 3 + c[3] * x * x * x * x / 4; };
    return F(hi) - F(lo);
}

}  // namespace

std::optional<double> bd_rate_percent(const std::vector<RdPoint>& reference,
                                      const std::vector<RdPoint>& test) {
    if (reference.size() < 4 || test.size() < 4) return std::nullopt;
    auto split = [](const std::vector<RdPoint>& pts, std::vector<double>& psnr, std::vector<double>& lr) {
        for (const RdPoint& p : pts) {
            psnr.push_back(p.psnr_db);
            lr.push_back(std::log(p.bpp));
        }
    };
    std::vector<double> p1, r1, p2, r2;
    split(reference, p1, r1);
    split(test, p2, r2);
    // Centre PSNR for a well-conditioned fit.
    const double mid = (p1.front() + p1.back()) / 2;
    for (double& v : p1) v -= mid;
    for (double& v : p2) v -= mid;
    const double lo = std::max(*std::min_element(p1.begin(), p1.end()), *std::min_element(p2.begin(), p2.end()));
    const double hi = std::min(*std::max_element(p1.begin(), p1.end()), *std::max_element(p2.begin(), p2.end()));
    if (!(hi > lo)) return std::nullopt;
    auto c1 = fit_cubic(p1, r1);
    auto c2 = fit_cubic(p2, r2);
    if (!c1 || !c2) return std::nullopt;
    const double diff = (integral(*c2, lo, hi) - integral(*c1, lo, hi)) / (hi - lo);
    return (std::exp(diff) - 1) * 100;
}

std::string rd_plot_svg(const std::vector<RdCurve>& curves, const std::string& title) {
    constexpr double W = 720, H = 480, L = 70, R = 170, T = 40, B = 60;
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const RdCurve& c : curves) {
        for (const RdPoint& p : c.points) {
            x0 = std::min(x0, p.bpp), x1 = std::max(x1, p.bpp);
            y0 = std::min(y0, p.psnr_db), y1 = std::max(y1, p.psnr_db);
        }
    }
    if (x0 > x1) x0 = 0, x1 = 1, y0 = 20, y1 = 50;
    x0 = 0;
    x1 = std::ceil(x1 * 2) / 2;
    y0 = std::floor(y0 / 2) * 2;
    y1 = std::ceil(y1 / 2) * 2;
    if (x1 <= x0) x1 = x0 + 1;
    if (y1 <= y0) y1 = y0 + 2;
    auto X = [&](double v) { return L + (v - x0) / (x1 - x0) * (W - L - R); };
    auto Y = [&](double v) { return H - B - (v - y0) / (y1 - y0) * (H - T - B); };
    std::ostringstream s;
    s << std::fixed << std::setprecision(1);
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << title << "</text>\n";
    // Axes, grid and ticks.
    for (int i = 0; i <= 10; ++i) {
        const double xv = x0 + (x1 - x0) * i / 10, yv = y0 + (y1 - y0) * i / 10;
        s << "<line x1=\"" << X(xv) << "\" y1=\"" << T << "\" x2=\"" << X(xv) << "\" y2=\"" << H - B
          << "\" stroke=\"#e4e4e4\"/>\n<text x=\"" << X(xv) << "\" y=\"" << H - B + 16
          << "\" text-anchor=\"middle\">" << std::setprecision(2) << xv << std::setprecision(1) << "</text>\n";
        s << "<line x1=\"" << L << "\" y1=\"" << Y(yv) << "\" x2=\"" << W - R << "\" y2=\"" << Y(yv)
          << "\" stroke=\"#e4e4e4\"/>\n<text x=\"" << L - 6 << "\" y=\"" << Y(yv) + 4
          << "\" text-anchor=\"end\">" << yv << "</text>\n";
    }
    s << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
      << "\" fill=\"none\" stroke=\"black\"/>\n"
      << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 18 << "\" text-anchor=\"middle\">bits per pixel</text>\n"
      << "<text x=\"18\" y=\"" << (T + H - B) / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 "
      << (T + H - B) / 2 << ")\">PSNR RGB (dB)</text>\n";
    const char* colors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
    for (std::size_t i = 0; i < curves.size(); ++i) {
        const char* col = colors[i % 6];
        std::vector<RdPoint> pts = curves[i].points;
        std::sort(pts.begin(), pts.end(), [](const RdPoint& a, const RdPoint& b) { return a.bpp < b.bpp; });
        s << "<polyline fill=\"none\" stroke=\"" << col << "\" stroke-width=\"2\" points=\"";
        for (const RdPoint& p : pts) s << X(p.bpp) << "," << Y(p.psnr_db) << " ";
        s << "\"/>\n";
        for (const RdPoint& p : pts) {
            s << "<circle cx=\"" << X(p.bpp) << "\" cy=\"" << Y(p.psnr_db) << "\" r=\"3\" fill=\"" << col << "\"/>\n";
        }
        const double ly = T + 20 + 20 * double(i);
        s << "<line x1=\"" << W - R + 12 << "\" y1=\"" << ly << "\" x2=\"" << W - R + 36 << "\" y2=\"" << ly
          << "\" stroke=\"" << col << "\" stroke-width=\"2\"/>\n<text x=\"" << W - R + 42 << "\" y=\""
          << ly + 4 << "\">" << curves[i].name << "</text>\n";
    }
    s << "</svg>\n";
    return s.str();
}

}  // namespace imgtool::bench
