// Plots as SVG for the reports (`imgtool demo`'s HTML page, `imgtool bench all`, the lossy
// bench's RD plot): x/y charts with one coloured series per curve — a polyline with markers, or
// markers only — a legend, linear or logarithmic axes with "nice" ticks (steps 1, 2 or 5 × 10^k,
// Heckbert, "Nice numbers for graph labels", Graphics Gems I, 1990) and titles. The output is a
// self-contained <svg> element (no scripts, no external fonts), so it can be written as a file
// or inlined into HTML; every text is XML-escaped.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace imgtool::cli {

struct PlotPoint {
    double x = 0, y = 0;
    std::string label;  // optional, drawn beside the marker (e.g. "q75")
};

struct PlotSeries {
    std::string name;
    std::vector<PlotPoint> points;
    bool line = true;  // false: markers only
};

struct PlotAxis {
    std::string title;
    bool log = false;  // log10 scale; non-positive values are left out
    std::optional<double> min, max;  // forced range; otherwise from the data, padded to ticks
};

struct Plot {
    std::string title;
    PlotAxis x, y;
    std::vector<PlotSeries> series;
    int width = 720, height = 440;
};

// The <svg> element of the plot (with xmlns, so it is also a valid standalone file). Points
// with non-finite coordinates are skipped; an empty plot draws its axes over [0, 1].
std::string plot_svg(const Plot& plot);

// `text` with &, <, >, " and ' replaced by entities.
std::string xml_escape(std::string_view text);

}  // namespace imgtool::cli
