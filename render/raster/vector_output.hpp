// Vector output of the rasterizer: the clipped, projected primitives of feedback mode
// (render/raster/feedback.hpp) written as SVG 1.1 or Encapsulated PostScript (EPSF 3.0, Adobe
// technical note 5002) instead of pixels — resolution-independent, the course's contrast of
// vector and raster formats.
//
// Styles:
//   wire — every triangle edge whose edge flag is set (so a quad shows its outline, not its
//          diagonal), every line and point, stroked, nothing filled. Hidden edges are NOT
//          removed: the back of a sphere shows through (there is no depth buffer in a vector
//          file; culled back faces are absent, as GL drew them). Edges shared by two triangles
//          are written once.
//   fill — flat-filled triangles in painter's order (render/raster/painter.hpp: depth sort,
//          Newell's tests, plane splits for interpenetrating triangles and cyclic overlaps),
//          each in the mean of its vertex colours; a hairline stroke of the same colour covers
//          the anti-aliasing seams a viewer leaves between adjacent triangles. Lines and points
//          are drawn on top of all triangles (they are not depth-sorted). No Gouraud gradients
//          and no textures (textures apply per fragment, after feedback).
// Colours: linear RGB from the pipeline, written as 8-bit sRGB (color/transfer.hpp), as the
// renderer's PNGs are; alpha is ignored. Coordinates: window pixels, `decimals` digits (2 by
// default: 1/100 pixel), trailing zeros dropped. SVG's y axis points down (y' = height − y);
// PostScript's points up like GL's window, so EPS coordinates are the window's, in points.
// Adjacent coplanar triangles are not merged into larger polygons: one <polygon> (or one `T`
// in PostScript) per triangle drawn, so the counts below are the elements written.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "color/core/error.hpp"
#include "render/raster/feedback.hpp"
#include "render/raster/painter.hpp"

namespace imgtool::render::raster {

enum class VectorStyle { wire, fill };
enum class VectorFormat { svg, eps };

struct VectorOptions {
    int width_px = 0, height_px = 0;  // the viewport the primitives were projected to
    VectorStyle style = VectorStyle::fill;
    std::optional<Vec3f> background_linear;  // a filled rectangle behind everything
    int decimals = 2;                        // 0..6 digits after the point
    double hairline_px = 0.5;                // fill: the seam-covering stroke
    double line_width_px = 1;                // wire edges and line primitives
    std::string title;                       // <title> / %%Title
    PainterOptions painter;
};

struct VectorStats {
    std::size_t polygons = 0, lines = 0, points = 0;  // elements written
    PainterStats painter;                              // fill only
};

struct VectorDocument {
    std::string text;
    VectorStats stats;
};

Result<VectorDocument> write_svg(std::span<const FeedbackPrimitive> primitives, const VectorOptions& options);
Result<VectorDocument> write_eps(std::span<const FeedbackPrimitive> primitives, const VectorOptions& options);
Result<VectorDocument> write_vector(VectorFormat format, std::span<const FeedbackPrimitive> primitives,
                                    const VectorOptions& options);

// ".svg" / ".eps" (any case) at the end of a path; nullopt otherwise.
std::optional<VectorFormat> vector_format_for_path(std::string_view path);
std::optional<VectorStyle> parse_vector_style(std::string_view name);  // "wire", "fill"

}  // namespace imgtool::render::raster
