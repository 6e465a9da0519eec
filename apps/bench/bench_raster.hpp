// `imgtool bench raster`: the rasterizer (render/raster) against Mesa's llvmpipe (OSMesa,
// apps/bench/osmesa_reference.hpp) on the same frames, drawn by one template over the GL-like
// type: the Stanford bunny and a generated mesh of about 2 million triangles at 1024×768,
// Gouraud shaded with one positional light, perspective view, depth test and back-face culling,
// submitted with draw_elements from vertex and normal arrays. A frame is clear + draw + finish;
// after the warm-ups the two renderers' frames alternate, so that load changes hit both alike.
// Per mesh: frame time (median and min), triangles/s and fragments/s of both (llvmpipe's
// fragments counted by an occlusion query), the ratio (ours / llvmpipe, throughput), our stage
// times (RasterStats) and the difference between the two images (PSNR, mean absolute
// difference, share of pixels off by > 2/255).
#pragma once

#include <string>

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

struct RasterBenchOptions {
    std::string bunny = "data/meshes/bunny.obj";
    int width = 1024, height = 768;
    int threads = 0;                 // ours and llvmpipe (LP_NUM_THREADS) alike; 0: all cores
    int mesh_triangles = 2000000;    // the generated mesh (a bumpy sphere), about this many
    bool skip_bunny = false, skip_mesh = false, skip_fill = false;
    std::string save_dir;            // non-empty: write both renders of each mesh as PNG there
    TimingOptions timing;
};

Result<Report> run_raster_bench(const RasterBenchOptions& options);

}  // namespace imgtool::bench
