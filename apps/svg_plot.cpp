#include "apps/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace imgtool::cli {

namespace {

// Ten distinguishable colours (the "category10" palette of d3/matplotlib).
constexpr const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

// Heckbert's nice number: the value of {1, 2, 5} × 10^k nearest to (round) or not below x.
double nice_number(double x, bool round) {
    const double e = std::floor(std::log10(x));
    const double f = x / std::pow(10.0, e);
    double n;
    if (round)
        n = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
    else
        n = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
    return n * std::pow(10.0, e);
}

struct Scale {
    bool log = false;
    double lo = 0, hi = 1;       // in data units (log: the value, > 0)
    std::vector<double> ticks;   // data units
    double to_unit(double v) const {  // 0..1 over the axis
        if (log) return (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
        return (v - lo) / (hi - lo);
    }
};

// Axis range and ticks: linear axes extend to multiples of a nice step (about 6 ticks), log
// axes to whole decades, with 2 and 5 in between when they span fewer than three decades.
Scale make_scale(const PlotAxis& axis, double dmin, double dmax) {
    Scale s;
    s.log = axis.log;
    if (!(dmin <= dmax)) {
        dmin = s.log ? 1 : 0;
        dmax = s.log ? 10 : 1;
    }
    if (axis.min) dmin = *axis.min;
    if (axis.max) dmax = *axis.max;
    if (s.log) {
        double a = std::floor(std::log10(dmin)), b = std::ceil(std::log10(dmax));
        if (b <= a) b = a + 1;
        s.lo = axis.min ? dmin : std::pow(10.0, a);
        s.hi = axis.max ? dmax : std::pow(10.0, b);
        const bool minor = b - a < 3;
        for (double d = a; d <= b; ++d) {
            for (double m : {1.0, 2.0, 5.0}) {
                if (m != 1 && !minor) continue;
                const double v = m * std::pow(10.0, d);
                if (v >= s.lo * (1 - 1e-9) && v <= s.hi * (1 + 1e-9)) s.ticks.push_back(v);
            }
        }
        return s;
    }
    if (dmax - dmin < 1e-12 * std::max(1.0, std::abs(dmax))) {
        const double pad = dmax == 0 ? 1 : std::abs(dmax) * 0.1;
        dmin -= pad;
        dmax += pad;
    }
    const double step = nice_number(nice_number(dmax - dmin, false) / 5, true);
    s.lo = axis.min ? dmin : std::floor(dmin / step) * step;
    s.hi = axis.max ? dmax : std::ceil(dmax / step) * step;
    for (double v = std::ceil(s.lo / step) * step; v <= s.hi + step * 1e-9; v += step)
        s.ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
    return s;
}

std::string tick_text(double v) {
    std::ostringstream s;
    s << std::setprecision(4) << v;
    return s.str();
}

bool usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

}  // namespace

std::string xml_escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&#39;"; break;
            default: out += c;
        }
    }
    return out;
}

std::string plot_svg(const Plot& plot) {
    const double W = plot.width, H = plot.height;
    // Legend column width from the longest series name (about 7 px per character at 12 px).
    std::size_t longest = 0;
    for (const PlotSeries& s : plot.series) longest = std::max(longest, s.name.size());
    const double R = 40 + 7.0 * double(std::min<std::size_t>(longest, 28)), L = 70, T = 40, B = 56;
    double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
    for (const PlotSeries& s : plot.series) {
        for (const PlotPoint& p : s.points) {
            if (!usable(p.x, plot.x.log) || !usable(p.y, plot.y.log)) continue;
            xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
            ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
        }
    }
    const Scale sx = make_scale(plot.x, xmin, xmax), sy = make_scale(plot.y, ymin, ymax);
    auto X = [&](double v) { return L + sx.to_unit(v) * (W - L - R); };
    auto Y = [&](double v) { return H - B - sy.to_unit(v) * (H - T - B); };

    std::ostringstream s;
    s << std::fixed << std::setprecision(1);
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" viewBox=\"0 0 " << W << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << (L + W - R) / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">"
      << xml_escape(plot.title) << "</text>\n";
    for (double v : sx.ticks) {
        s << "<line x1=\"" << X(v) << "\" y1=\"" << T << "\" x2=\"" << X(v) << "\" y2=\"" << H - B
          << "\" stroke=\"#e4e4e4\"/><text x=\"" << X(v) << "\" y=\"" << H - B + 16
          << "\" text-anchor=\"middle\">" << tick_text(v) << "</text>\n";
    }
    for (double v : sy.ticks) {
        s << "<line x1=\"" << L << "\" y1=\"" << Y(v) << "\" x2=\"" << W - R << "\" y2=\"" << Y(v)
          << "\" stroke=\"#e4e4e4\"/><text x=\"" << L - 6 << "\" y=\"" << Y(v) + 4
          << "\" text-anchor=\"end\">" << tick_text(v) << "</text>\n";
    }
    s << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\""
      << H - T - B << "\" fill=\"none\" stroke=\"black\"/>\n"
      << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 14 << "\" text-anchor=\"middle\">"
      << xml_escape(plot.x.title) << (plot.x.log ? " (log scale)" : "") << "</text>\n"
      << "<text x=\"18\" y=\"" << (T + H - B) / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 "
      << (T + H - B) / 2 << ")\">" << xml_escape(plot.y.title) << (plot.y.log ? " (log scale)" : "")
      << "</text>\n";
    // Point labels are placed greedily: beside the marker above right, else below right, above
    // left, below left, or further out, the first spot whose box (about 6 px per character at
    // 10 px) overlaps no label placed before and no marker; else above right anyway.
    struct Box {
        double x0, y0, x1, y1;
        bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
    };
    std::vector<Box> taken;
    for (const PlotSeries& series : plot.series)
        for (const PlotPoint& p : series.points)
            if (usable(p.x, plot.x.log) && usable(p.y, plot.y.log))
                taken.push_back({X(p.x) - 4, Y(p.y) - 4, X(p.x) + 4, Y(p.y) + 4});
    auto place_label = [&](double cx, double cy, const std::string& label) {
        const double w = 6.0 * double(label.size()), h = 10;
        const double spots[][2] = {{5, -5}, {5, 13}, {-5 - w, -5}, {-5 - w, 13}, {5, -16}, {5, 24}, {-5 - w, -16}, {-5 - w, 24}};
        for (const auto& d : spots) {
            const Box b{cx + d[0], cy + d[1] - h + 1, cx + d[0] + w, cy + d[1] + 1};
            if (b.x0 < L || b.x1 > W - R || b.y0 < T || b.y1 > H - B) continue;
            if (std::none_of(taken.begin(), taken.end(), [&](const Box& o) { return o.overlaps(b); })) {
                taken.push_back(b);
                return std::pair{cx + d[0], cy + d[1]};
            }
        }
        return std::pair{cx + 5, cy - 5};
    };
    for (std::size_t i = 0; i < plot.series.size(); ++i) {
        const PlotSeries& series = plot.series[i];
        const char* col = kColors[i % std::size(kColors)];
        std::vector<PlotPoint> pts;
        for (const PlotPoint& p : series.points)
            if (usable(p.x, plot.x.log) && usable(p.y, plot.y.log)) pts.push_back(p);
        if (series.line && pts.size() > 1) {
            std::stable_sort(pts.begin(), pts.end(),
                             [](const PlotPoint& a, const PlotPoint& b) { return a.x < b.x; });
            s << "<polyline fill=\"none\" stroke=\"" << col << "\" stroke-width=\"2\" points=\"";
            for (const PlotPoint& p : pts) s << X(p.x) << "," << Y(p.y) << " ";
            s << "\"/>\n";
        }
        // Markers differ in shape as well as colour (circle, square, diamond), for grey prints.
        for (const PlotPoint& p : pts) {
            const double cx = X(p.x), cy = Y(p.y);
            switch (i % 3) {
                case 0:
                    s << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"3.5\" fill=\"" << col << "\"/>";
                    break;
                case 1:
                    s << "<rect x=\"" << cx - 3 << "\" y=\"" << cy - 3 << "\" width=\"6\" height=\"6\" fill=\""
                      << col << "\"/>";
                    break;
                default:
                    s << "<path d=\"M" << cx << " " << cy - 4 << "L" << cx + 4 << " " << cy << "L" << cx
                      << " " << cy + 4 << "L" << cx - 4 << " " << cy << "Z\" fill=\"" << col << "\"/>";
            }
            if (!p.label.empty()) {
                const auto [lx, ly] = place_label(cx, cy, p.label);
                s << "<text x=\"" << lx << "\" y=\"" << ly << "\" font-size=\"10\" fill=\"" << col << "\">"
                  << xml_escape(p.label) << "</text>";
            }
            s << "\n";
        }
        const double ly = T + 12 + 18 * double(i);
        s << "<line x1=\"" << W - R + 10 << "\" y1=\"" << ly << "\" x2=\"" << W - R + 30 << "\" y2=\"" << ly
          << "\" stroke=\"" << col << "\" stroke-width=\"2\"" << (series.line ? "" : " stroke-dasharray=\"2 3\"")
          << "/><text x=\"" << W - R + 36 << "\" y=\"" << ly + 4 << "\">" << xml_escape(series.name)
          << "</text>\n";
    }
    s << "</svg>\n";
    return s.str();
}

}  // namespace imgtool::cli
