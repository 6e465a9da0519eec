// Primitive assembly with GL's provoking vertices (see detail/assembly.hpp).
#include "render/raster/detail/assembly.hpp"

namespace imgtool::render::raster::detail {

AssembledKind assembled_kind(Primitive mode) {
    switch (mode) {
        case Primitive::points: return AssembledKind::point;
        case Primitive::lines:
        case Primitive::line_strip:
        case Primitive::line_loop: return AssembledKind::line;
        default: return AssembledKind::triangle;
    }
}

std::uint32_t assembled_count(Primitive mode, std::uint32_t n) {
    switch (mode) {
        case Primitive::points: return n;
        case Primitive::lines: return n / 2;
        case Primitive::line_strip: return n >= 2 ? n - 1 : 0;
        case Primitive::line_loop: return n >= 2 ? n : 0;
        case Primitive::triangles: return n / 3 * 1;
        case Primitive::triangle_strip:
        case Primitive::triangle_fan:
        case Primitive::polygon: return n >= 3 ? n - 2 : 0;
        case Primitive::quads: return n / 4 * 2;
        case Primitive::quad_strip: return n >= 4 ? (n / 2 - 1) * 2 : 0;
    }
    return 0;
}

AssembledPrim assemble(Primitive mode, std::uint32_t n, std::uint32_t i) {
    AssembledPrim p{};
    switch (mode) {
        case Primitive::points:
            p.v[0] = p.v[1] = p.v[2] = p.provoking = i;
            break;
        case Primitive::lines:  // segment i: 2i, 2i+1; provoking 2i+1
            p.v[0] = 2 * i;
            p.v[1] = p.v[2] = p.provoking = 2 * i + 1;
            break;
        case Primitive::line_strip:  // i, i+1; provoking i+1
            p.v[0] = i;
            p.v[1] = p.v[2] = p.provoking = i + 1;
            break;
        case Primitive::line_loop:  // the closing segment n−1 → 0 has provoking vertex 0
            p.v[0] = i;
            p.v[1] = p.v[2] = p.provoking = (i + 1 == n) ? 0 : i + 1;
            break;
        case Primitive::triangles:
            p.v[0] = 3 * i;
            p.v[1] = 3 * i + 1;
            p.v[2] = p.provoking = 3 * i + 2;
            break;
        case Primitive::triangle_strip:
            // Odd triangles swap their first two vertices so that all keep the strip's winding.
            p.v[0] = (i & 1) ? i + 1 : i;
            p.v[1] = (i & 1) ? i : i + 1;
            p.v[2] = p.provoking = i + 2;
            break;
        case Primitive::triangle_fan:
            p.v[0] = 0;
            p.v[1] = i + 1;
            p.v[2] = p.provoking = i + 2;
            break;
        case Primitive::polygon: {
            // Fan 0, i+1, i+2; provoking vertex: the first (table 2.8). Only the outline is a
            // polygon edge: (0, 1), every (i+1, i+2), and (n−1, 0).
            p.v[0] = p.provoking = 0;
            p.v[1] = i + 1;
            p.v[2] = i + 2;
            p.edges = std::uint8_t(2 | (i == 0 ? 1 : 0) | (i + 3 == n ? 4 : 0));
            break;
        }
        case Primitive::quads: {
            // Quad q = (a, b, c, d) as triangles (a, b, c) and (a, c, d); provoking d.
            const std::uint32_t q = i / 2, a = 4 * q;
            p.provoking = a + 3;
            if (i % 2 == 0) {
                p.v[0] = a; p.v[1] = a + 1; p.v[2] = a + 2;
                p.edges = 1 | 2;
            } else {
                p.v[0] = a; p.v[1] = a + 2; p.v[2] = a + 3;
                p.edges = 2 | 4;
            }
            break;
        }
        case Primitive::quad_strip: {
            // Quad q uses 2q, 2q+1, 2q+3, 2q+2 (in that order around it); provoking 2q+3.
            const std::uint32_t q = i / 2, a = 2 * q, b = a + 1, c = a + 3, d = a + 2;
            p.provoking = c;
            if (i % 2 == 0) {
                p.v[0] = a; p.v[1] = b; p.v[2] = c;
                p.edges = 1 | 2;
            } else {
                p.v[0] = a; p.v[1] = c; p.v[2] = d;
                p.edges = 2 | 4;
            }
            break;
        }
    }
    return p;
}

}  // namespace imgtool::render::raster::detail
