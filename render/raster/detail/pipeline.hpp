// The two halves of the deferred pipeline (private to render/raster):
// build_batch — vertex transform, primitive assembly, trivial reject, culling, lighting of the
// vertices that survive, homogeneous clipping, perspective divide, viewport mapping and binning
// (geometry.cpp); rasterize_batches — the tile pass: triangle setup with edge functions and the
// fill rule, lines, points, interpolation, the fragment operations (rasterizer.cpp).
#pragma once

#include <memory>
#include <vector>

#include "render/raster/detail/assembly.hpp"
#include "render/raster/detail/batch.hpp"
#include "render/raster/framebuffer.hpp"
#include "render/raster/stats.hpp"
#include "render/scene/vec.hpp"

namespace imgtool::render::raster::detail {

// One attribute source: `size` floats per vertex every `stride` floats, or the current value.
struct AttribSource {
    const float* data = nullptr;
    int size = 4;
    int stride = 0;  // floats between consecutive vertices (0: tightly packed = size)
};

struct DrawInput {
    Primitive mode = Primitive::triangles;
    int first = 0, count = 0;
    const std::uint32_t* indices = nullptr;  // nullptr: vertices first .. first + count − 1
    AttribSource position, normal, color, texcoord;
    Vec3f current_normal{0, 0, 1};
    Vec4f current_color{1, 1, 1, 1};
    Vec4f current_texcoord{0, 0, 0, 1};
};

struct GeometryState {
    Mat4 modelview, projection, texture, object_to_world;
    int viewport[4] = {0, 0, 1, 1};
    double depth_near = 0, depth_far = 1;
    bool cull = false;
    Face cull_face = Face::back;
    FrontFace front_face = FrontFace::ccw;
    PolygonMode mode_front = PolygonMode::fill, mode_back = PolygonMode::fill;
    bool normalize = false, rescale_normal = false;
    float line_width = 1;
    FragmentState fragment;  // copied into the batch
    TexGen texgen[2];        // s, t
    LightingState lighting;  // used when fragment.lighting
    int tile = 64, tiles_x = 1, tiles_y = 1;
    int threads = 1;
    bool simd = true;
    bool feedback = false;  // record primitives in Chunk::feedback instead of binning them
};

// A triangle (or line, point) that survived reject and cull, between the passes.
struct Survivor {
    std::uint32_t v[3];
    std::uint32_t provoking;
    std::uint8_t back;
    std::uint8_t clip;   // union of the vertices' outcodes (0: no clipping)
    std::uint8_t edges;
    AssembledKind kind;
};

// Per-draw temporaries of build_batch, kept by the Context so that their memory is reused.
struct GeometryScratch {
    std::vector<float> clip;
    std::vector<std::uint8_t> codes, marks;
    std::vector<std::vector<Survivor>> survivors;
};

// Fills `out` (whose buffers are reused: it may hold an earlier batch).
void build_batch(const DrawInput& in, const GeometryState& gs, Batch& out, GeometryScratch& scratch,
                 RasterStats& stats);

struct TileGrid {
    int tile = 64, tiles_x = 1, tiles_y = 1;
};
void rasterize_batches(const Batch* batches, std::size_t count, Framebuffer& fb, const TileGrid& grid,
                       int threads, bool simd, RasterStats& stats);

// Runs f(item, worker) for item = 0..n−1 on up to `threads` threads (inline when 1 or n ≤ 1).
void parallel_for(int n, int threads, const std::function<void(int, int)>& f);

}  // namespace imgtool::render::raster::detail
