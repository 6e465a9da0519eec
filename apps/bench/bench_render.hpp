// `imgtool bench render`: (1) for each example scene, each anti-aliasing mode and sample count,
// the render time (median of >= 5 runs) and the RMSE against a high-sample reference render
// of the same scene (jittered, --ref-spp samples) — accuracy per second; (2) primary-ray
// throughput (Mrays/s, nearest hit with normal and uv) on the bunny and on a generated mesh of
// about 2 million triangles, with Embree's rtcIntersect1 on the same rays, the same threads
// and the same scheduler in the same run, and the ratio.
#pragma once

#include <string>
#include <vector>

#include "apps/bench/harness.hpp"

namespace imgtool::bench {

struct RenderBenchOptions {
    std::string scene_dir = "data/scenes";
    std::vector<std::string> scenes = {"whitted", "bunny", "polygons", "dof", "billboards", "animation", "bounce"};
    // The adaptive sampler's thresholds measured (its time-against-error curve; 0.08 is the
    // default of `imgtool render --aa adaptive`, chosen from this curve).
    std::vector<double> adaptive_thresholds = {0.32, 0.24, 0.16, 0.12, 0.08, 0.06, 0.04, 0.02};
    std::string plot;  // SVG of render time vs RMSE per scene and mode, when set
    int width = 160, height = 120;
    int ref_spp = 256;
    int threads = 2;
    int mesh_triangles = 2000000;
    int ray_width = 1024, ray_height = 768;  // the resolution of the Whitted target
    int forest_instances = 10000;  // instances of the generated mesh in the instancing row (0: none)
    bool skip_aa = false, skip_rays = false;
    TimingOptions timing;
};

Result<Report> run_render_bench(const RenderBenchOptions& options);

}  // namespace imgtool::bench
