// Names of the error codes (see gl_types.hpp) and the statistics' sum (stats.hpp).
#include "render/raster/gl_types.hpp"
#include "render/raster/stats.hpp"

namespace imgtool::render::raster {

const char* gl_error_name(GlError e) {
    switch (e) {
        case GlError::no_error: return "NO_ERROR";
        case GlError::invalid_enum: return "INVALID_ENUM";
        case GlError::invalid_value: return "INVALID_VALUE";
        case GlError::invalid_operation: return "INVALID_OPERATION";
        case GlError::stack_overflow: return "STACK_OVERFLOW";
        case GlError::stack_underflow: return "STACK_UNDERFLOW";
        case GlError::out_of_memory: return "OUT_OF_MEMORY";
    }
    return "?";
}

RasterStats& RasterStats::operator+=(const RasterStats& o) {
    vertices_in += o.vertices_in;
    vertices_lit += o.vertices_lit;
    triangles_in += o.triangles_in;
    triangles_trivially_rejected += o.triangles_trivially_rejected;
    triangles_culled += o.triangles_culled;
    triangles_clipped += o.triangles_clipped;
    triangles_rasterized += o.triangles_rasterized;
    lines_rasterized += o.lines_rasterized;
    points_rasterized += o.points_rasterized;
    fragments_shaded += o.fragments_shaded;
    fragments_depth_rejected += o.fragments_depth_rejected;
    fragments_discarded += o.fragments_discarded;
    samples_covered += o.samples_covered;
    transform_s += o.transform_s;
    lighting_s += o.lighting_s;
    setup_s += o.setup_s;
    raster_s += o.raster_s;
    return *this;
}

}  // namespace imgtool::render::raster
