// Primitive assembly (OpenGL 2.1 §2.6.1): which vertices of a begin/end sequence (or of a
// vertex-array draw) form the i-th triangle, line or point of each primitive mode, with GL's
// provoking vertex (table 2.8, the vertex whose colour flat shading uses) and, for quads and
// polygons, the edge flags that say which triangle edges are edges of the polygon (polygon
// mode LINE draws those only, §3.5.4).
#pragma once

#include <cstdint>

#include "render/raster/gl_types.hpp"

namespace imgtool::render::raster::detail {

enum class AssembledKind : std::uint8_t { triangle, line, point };

struct AssembledPrim {
    std::uint32_t v[3];       // positions in the vertex sequence (0-based)
    std::uint32_t provoking;
    std::uint8_t edges = 7;   // bit i: edge v[i] → v[(i+1)%3] is a polygon edge
};

AssembledKind assembled_kind(Primitive mode);
// How many triangles/lines/points n vertices of `mode` make (incomplete primitives dropped).
std::uint32_t assembled_count(Primitive mode, std::uint32_t n);
// The i-th of them (i < assembled_count).
AssembledPrim assemble(Primitive mode, std::uint32_t n, std::uint32_t i);

}  // namespace imgtool::render::raster::detail
