// The ray tracer's entry point: plans the frame (render/ray/plan.hpp), builds the acceleration
// structure, and renders the image in 16×16 tiles on all cores. Output is identical for any
// thread count: tiles are fixed, every pixel's random numbers come from a generator seeded by
// the pixel's coordinates and the frame, and the per-thread statistics are summed at the end.
#pragma once

#include <functional>
#include <vector>

#include "color/core/error.hpp"
#include "color/core/image.hpp"
#include "render/ray/plan.hpp"
#include "render/ray/intersect.hpp"
#include "render/ray/sampling.hpp"
#include "render/scene/scene.hpp"
#include "render/ray/stats.hpp"

namespace imgtool::render {

struct RenderOptions {
    int width = 0, height = 0;  // 0: the scene camera's
    int spp = 1;                // samples per pixel (jitter: rounded to n×n; DOF lens samples)
    AaMode aa = AaMode::center;
    int max_depth = -1;         // -1: the scene's
    double min_weight = -1;     // -1: the scene's
    // adaptive: the relative standard error at which a pixel stops (render/ray/adaptive.hpp);
    // subdivide: the largest channel difference of a corner from the corners' mean.
    // Negative: the mode's default (adaptive 0.08, subdivide 0.05).
    double adaptive_threshold = -1;
    // adaptive: at most 4^levels samples per pixel (levels ≥ 1); subdivide: subdivisions per
    // pixel at most (4^levels sub-squares).
    int adaptive_levels = 3;
    int threads = 0;            // 0: all hardware threads
    AccelChoice accel = AccelChoice::automatic;
    bool aov = false;           // also fill depth, normal, albedo
    // Pinhole primary rays of the centre and corner grids are traced in 8×8 packets
    // (render/ray/packet.hpp); false traces every ray alone (same image up to hit ties).
    bool packets = true;
    // With packets: the shadow rays of a primary packet's hits towards each point or spot light
    // are traced together, from the light (render/ray/tracer.cpp, shadow_packets). Off by
    // default: measured on the shipped scenes (README, "Shadow rays") it visits up to 12× fewer
    // nodes but takes 2–13 % more time than the shadow rays one by one.
    bool shadow_packets = false;
    // Shadow rays test the last occluder of their light first (render/ray/shade.hpp,
    // ShadowCache): the same image. Off by default: measured on the shipped scenes it saves
    // 2–7 % of the node visits, and the trace time goes from 3 % less to 4 % more (README,
    // "Shadow rays").
    bool shadow_cache = false;
    std::uint64_t seed = 0;
    int frame = 0;
    // Called from worker threads with (tiles done, tiles total); must be thread-safe.
    std::function<void(int, int)> progress;
};

struct RenderResult {
    int width = 0, height = 0;
    std::vector<float> rgb;     // linear, width·height·3
    std::vector<float> depth;   // width·height (inf: background), when aov
    std::vector<float> normal;  // width·height·3, when aov
    std::vector<float> albedo;  // width·height·3, when aov
    Stats stats;
    RenderPlan plan;
    StageTimes times;
    int threads = 1;
    std::size_t accel_nodes = 0;
    SceneIntersector::Memory memory;  // triangles and acceleration structures, bytes
    std::size_t triangles = 0;        // triangles of the scene (meshes flattened)
};

Result<RenderResult> render(const Scene& scene, const RenderOptions& options);

// The linear RGB result as an 8-bit sRGB image (IEC 61966-2-1 encoding, clamped).
Result<Image> to_srgb8(const RenderResult& r);
// The linear RGB result as a float image tagged linear sRGB.
Result<Image> to_linear_float(const RenderResult& r);

}  // namespace imgtool::render
