// Feedback mode (OpenGL 2.1 §5.3, glRenderMode(GL_FEEDBACK)): instead of rasterizing, a draw
// returns its primitives after transformation, lighting, clipping and the viewport mapping —
// what vector output (SVG, EPS) is drawn from.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "render/raster/vecf.hpp"

namespace imgtool::render::raster {

struct FeedbackPrimitive {
    enum class Kind : unsigned char { point, line, triangle };
    Kind kind = Kind::triangle;
    // Window coordinates (x right, y up, in pixels; z the window depth in [0, 1]) of the
    // 1, 2 or 3 vertices, counter-clockwise for front-facing triangles.
    std::array<Vec3f, 3> window{};
    // Vertex colours (lit, clamped as the fragment stage would see them); flat shading gives
    // every vertex the provoking vertex's colour.
    std::array<Vec4f, 3> color{};
    bool back = false;       // back-facing triangle
    std::uint8_t edges = 7;  // bit i: edge i → i+1 is an edge of the original polygon
};

}  // namespace imgtool::render::raster
