// Bjøntegaard delta rate and the SVG rate-distortion plot (drawn by apps/svg_plot.hpp); see
// rd_curves.hpp.
#include "apps/bench/rd_curves.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "apps/svg_plot.hpp"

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
    cli::Plot plot;
    plot.title = title;
    plot.x = {"bits per pixel", false, 0.0, {}};  // from 0: rates compare as proportions
    plot.y = {"PSNR RGB (dB)", false, {}, {}};
    for (const RdCurve& c : curves) {
        cli::PlotSeries s;
        s.name = c.name;
        for (const RdPoint& p : c.points) s.points.push_back({p.bpp, p.psnr_db, ""});
        plot.series.push_back(std::move(s));
    }
    return cli::plot_svg(plot);
}

}  // namespace imgtool::bench
