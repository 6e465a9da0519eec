// What the rasterizer did and skipped, for --stats and the bench: primitives in, rejected by
// the clip test, clipped, culled, rasterized; fragments shaded and depth-rejected; vertices
// lit; time per stage.
#pragma once

#include <cstdint>

namespace imgtool::render::raster {

struct RasterStats {
    std::uint64_t vertices_in = 0;            // vertices submitted
    std::uint64_t vertices_lit = 0;           // lighting evaluations (per vertex and side)
    std::uint64_t triangles_in = 0;           // after primitive assembly (quads: 2, polygons: n − 2)
    std::uint64_t triangles_trivially_rejected = 0;  // all vertices outside one clip plane
    std::uint64_t triangles_culled = 0;       // back/front faces, zero area
    std::uint64_t triangles_clipped = 0;      // crossed a clip plane and were cut
    std::uint64_t triangles_rasterized = 0;   // window-space triangles set up (after clipping)
    std::uint64_t lines_rasterized = 0;
    std::uint64_t points_rasterized = 0;
    std::uint64_t fragments_shaded = 0;       // fragments that passed the depth test and were coloured
    std::uint64_t fragments_depth_rejected = 0;  // early depth test, before shading
    std::uint64_t fragments_discarded = 0;    // alpha or stencil test failed (after shading)
    std::uint64_t samples_covered = 0;        // covered sub-samples (= fragments without MSAA)
    // seconds, summed over draws (raster_s is the wall time of the tile pass)
    double transform_s = 0, lighting_s = 0, setup_s = 0, raster_s = 0;

    RasterStats& operator+=(const RasterStats& o);
};

}  // namespace imgtool::render::raster
