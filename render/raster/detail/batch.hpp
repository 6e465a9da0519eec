// The rasterizer's deferred work (private to render/raster): a draw call becomes a Batch — a
// snapshot of the state that fragments need, the window-space vertices, and the primitives
// binned into screen tiles — and the tile pass (rasterizer.cpp) walks the batches in order.
//
// Determinism: a batch is processed in fixed-size chunks of primitives (kChunkPrimitives, not
// a per-thread split), every chunk has its own primitive list and per-tile bins, and a tile
// visits batch by batch, chunk by chunk, primitive by primitive: the submission order of
// OpenGL, whatever the number of threads.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "render/raster/clip.hpp"
#include "render/raster/context.hpp"
#include "render/raster/feedback.hpp"
#include "render/raster/gl_types.hpp"
#include "render/raster/detail/span_shader.hpp"
#include "render/raster/lighting.hpp"
#include "render/raster/texture_unit.hpp"

namespace imgtool::render::raster::detail {

inline constexpr int kSubpixelBits = 8;  // window x, y on a 1/256-pixel grid
inline constexpr int kSubpixel = 1 << kSubpixelBits;
inline constexpr int kChunkPrimitives = 16384;

// Layout of the varyings of one batch (offsets into a vertex's floats; −1: absent).
struct VaryingLayout {
    int count = 0;
    int primary = -1;    // rgba: lit (or current) colour
    int secondary = -1;  // rgb: separate specular (lit Gouraud/flat only)
    int eye_pos = -1;    // xyz: eye-space position (per-pixel Phong)
    int eye_normal = -1; // xyz (per-pixel Phong)
    int world_pos = -1;  // xyz (procedural / fragment textures)
    int texcoord = -1;   // s, t, q (the fragment uses s/q, t/q)
};

// A window-space vertex: x, y in 1/256 pixels, z in [0, 1] (after the depth range), 1/w, and the
// varyings divided by w (so that the rasterizer interpolates them linearly in screen space and
// multiplies back by the interpolated w: perspective correction, the course's α(β)).
struct WindowVertices {
    int stride = 0;                  // floats per vertex: 4 + varyings
    std::vector<std::int32_t> xy;    // 2 per vertex
    std::vector<float> data;         // stride per vertex: z, 1/w, pad, pad, varyings/w
    std::uint32_t size() const { return stride ? std::uint32_t(data.size() / stride) : 0; }
    std::uint32_t add(std::int32_t x, std::int32_t y) {
        xy.push_back(x);
        xy.push_back(y);
        data.resize(data.size() + stride);
        return size() - 1;
    }
    float* at(std::uint32_t i) { return &data[std::size_t(i) * stride]; }
    const float* at(std::uint32_t i) const { return &data[std::size_t(i) * stride]; }
};

enum class PrimKind : std::uint8_t { triangle, line, point };

struct Prim {
    std::uint32_t v[3];         // window vertices (of the batch, or of the chunk when bit 31 set)
    std::uint32_t provoking;    // vertex whose colour flat shading uses
    PrimKind kind;
    std::uint8_t back;          // 1: back-facing (two-sided lighting, per-pixel Phong)
};
inline constexpr std::uint32_t kChunkVertexBit = 0x80000000u;

struct Chunk {
    std::vector<Prim> prims;
    std::vector<FeedbackPrimitive> feedback;  // feedback mode: what would have been rasterized
    WindowVertices vertices;                  // vertices made by clipping
    std::vector<std::vector<std::uint32_t>> bins;  // per tile: indices into prims
};

// What fragments need, frozen at draw time.
struct FragmentState {
    // §4.1.2 scissor (window rectangle x, y, w, h)
    bool scissor = false;
    int scissor_box[4] = {0, 0, 0, 0};
    // §4.1.4 alpha test
    bool alpha_test = false;
    CompareFunc alpha_func = CompareFunc::always;
    float alpha_ref = 0;
    // §4.1.5 stencil test and operations
    bool stencil_test = false;
    CompareFunc stencil_func = CompareFunc::always;
    std::uint8_t stencil_ref = 0, stencil_value_mask = 0xff, stencil_write_mask = 0xff;
    StencilOp stencil_fail = StencilOp::keep, depth_fail = StencilOp::keep, depth_pass = StencilOp::keep;
    // §4.1.6 depth test
    bool depth_test = false;
    CompareFunc depth_func = CompareFunc::less;
    bool depth_write = true;
    // §4.1.8 blending (equation FUNC_ADD)
    bool blend = false;
    BlendFactor blend_src = BlendFactor::one, blend_dst = BlendFactor::zero;
    float blend_color[4] = {0, 0, 0, 0};
    // §4.2.2 colour write mask
    bool color_write[4] = {true, true, true, true};
    // The depth test can run before shading unless a test that needs the colour (alpha) or
    // stencil operations that depend on its outcome come first.
    bool late_depth() const { return alpha_test || stencil_test; }
    bool clamp = true;             // clamp fragment colours to [0, 1] (GL fixed-point buffers)
    Shading shading = Shading::gouraud;
    bool lighting = false;
    bool separate_specular = false;  // LIGHT_MODEL_COLOR_CONTROL = SEPARATE_SPECULAR_COLOR
    VaryingLayout layout;
    // per-pixel Phong: the lighting state (materials with colour material applied per
    // fragment from the interpolated colour)
    std::shared_ptr<const LightingState> light_state;
    // No enabled light reaches the material (lights_reach_nothing): per-pixel lighting reduces to
    // this constant (emission + ambient · light-model ambient), computed once per draw.
    bool constant_light = false;
    LitColor constant_color{};
    FragmentTexture texture;  // the scene renderer's procedural hook
    TextureUnitState tex;     // the texture unit (texture_2d enabled and an image bound)
    SamplerView tex_view;     // its texture for the single-precision lookup (span_shader.hpp)
    float point_size = 1;
    float line_width = 1;
};

// A deferred clear (§4.2.3): the rectangle (scissor box applied) and what clear() was told; the
// tile pass clears each tile's part when it reaches the command, so that the cleared tile is in
// the cache when the draws after it touch it.
struct ClearCommand {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    unsigned mask = 0;
    float rgba[4] = {0, 0, 0, 0};
    bool color_mask[4] = {true, true, true, true};
    float depth = 1;
    bool depth_mask = true;
    std::uint8_t stencil = 0, stencil_mask = 0xff;
};

struct Batch {
    bool is_clear = false;  // a ClearCommand, not a draw
    ClearCommand clear;
    FragmentState fs;
    WindowVertices vertices;       // one per transformed vertex (front side), then back-lit copies
    std::vector<Chunk> chunks;
};

}  // namespace imgtool::render::raster::detail
