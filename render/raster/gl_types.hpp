// The enumerations of the rasterizer's GL-like API (render/raster/context.hpp): primitive modes,
// capabilities, compare functions, faces, polygon modes, matrix modes and the error codes of
// OpenGL 1.x (OpenGL 2.1 specification §2.5 errors, §2.6 begin/end, §3.5 polygons, §4.1 fragment
// operations), as C++ scoped enums instead of GLenum values.
#pragma once

#include <cstdint>

namespace imgtool::render::raster {

// OpenGL 2.1 §2.6.1: the ten primitive modes of glBegin.
enum class Primitive : std::uint8_t {
    points, lines, line_strip, line_loop, triangles, triangle_strip, triangle_fan, quads,
    quad_strip, polygon
};

// glEnable / glDisable targets (lights are enabled with enable_light).
enum class Capability : std::uint8_t {
    depth_test, cull_face, lighting, color_material, normalize, rescale_normal,
    // fragment operations of part 2 (state exists so that they plug in)
    scissor_test, alpha_test, stencil_test, blend, texture_2d, texture_gen_s, texture_gen_t,
    count
};

// OpenGL 2.1 §4.1.5/§4.1.6: depth (and stencil/alpha) compare functions.
enum class CompareFunc : std::uint8_t { never, less, equal, lequal, greater, notequal, gequal, always };

enum class Face : std::uint8_t { front, back, front_and_back };

// §4.1.4: stencil operations (the wrapping pair of GL 1.4 included).
enum class StencilOp : std::uint8_t { keep, zero, replace, incr, decr, invert, incr_wrap, decr_wrap };

// §4.1.8, table 4.1/4.2: blend factors (the constant-colour ones of GL 1.4 included).
enum class BlendFactor : std::uint8_t {
    zero, one, src_color, one_minus_src_color, dst_color, one_minus_dst_color, src_alpha,
    one_minus_src_alpha, dst_alpha, one_minus_dst_alpha, constant_color, one_minus_constant_color,
    constant_alpha, one_minus_constant_alpha, src_alpha_saturate
};
enum class FrontFace : std::uint8_t { ccw, cw };          // §2.14.1: ccw is the default
enum class PolygonMode : std::uint8_t { point, line, fill };  // §3.5.4
enum class ShadeModel : std::uint8_t { flat, smooth };       // §2.14.7 (smooth = Gouraud)
enum class MatrixMode : std::uint8_t { modelview, projection, texture };

// §2.5: errors are recorded, the offending command is ignored, get_error() returns and clears.
enum class GlError : std::uint8_t {
    no_error, invalid_enum, invalid_value, invalid_operation, stack_overflow, stack_underflow,
    out_of_memory
};
const char* gl_error_name(GlError e);

// glClear mask bits.
enum ClearBits : unsigned {
    color_buffer_bit = 1, depth_buffer_bit = 2, stencil_buffer_bit = 4, accum_buffer_bit = 8
};

// §4.2.4: glAccum operations.
enum class AccumOp : std::uint8_t { accum, load, ret, mult, add };

}  // namespace imgtool::render::raster
