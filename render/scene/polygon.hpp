// Polygon geometry of the scene (both renderers use it): the course's point-in-polygon test by
// counting crossings of the positive x-axis (a vertex on the axis counts as above it, so an edge
// touching the axis at a vertex is counted once), and the preparation of a scene polygon: its
// normal by Newell's method (robust for concave polygons), plane offset, bounds, and the
// coordinate dropped for the 2D projection (the normal's largest component).
#pragma once

#include <span>

#include "render/scene/scene.hpp"

namespace imgtool::render {

// True when (px, py) lies inside the closed polygon of n = xy.size()/2 vertices
// (x0, y0, x1, y1, ...), in the even-odd sense.
bool point_in_polygon(std::span<const double> xy, double px, double py);

// Fills normal, d, bounds and drop of p; false for fewer than 3 vertices, zero area or vertices
// off one plane (relative tolerance 1e-6 of the polygon's size).
bool prepare_polygon(Polygon& p);

}  // namespace imgtool::render
