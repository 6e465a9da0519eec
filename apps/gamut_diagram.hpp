// The CIE 1931 xy chromaticity diagram as a picture: the spectral locus filled with (clipped)
// sRGB renderings of its chromaticities, the purple line, a 0.1 grid with labels, one triangle
// and white point per RGB space, optional polygon outlines (the printer model), and a scatter of
// chromaticities (an image's pixels) with points outside the first gamut highlighted.
#pragma once

#include <string>
#include <vector>

#include "color/chromaticity.hpp"
#include "color/core/image.hpp"

namespace imgtool::cli {

struct DiagramOutline {
    std::string label;
    std::vector<color::Chromaticity> polygon;  // closed
    std::optional<color::Chromaticity> white;
};

struct DiagramPoints {
    std::vector<color::Chromaticity> inside, outside;
};

Image draw_chromaticity_diagram(int size, const std::vector<DiagramOutline>& outlines,
                                const DiagramPoints& points);

}  // namespace imgtool::cli
