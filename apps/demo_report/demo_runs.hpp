// What the demo's report shows, computed in memory: the pipeline (apps/pipeline/pipeline.hpp,
// the same encode → decode → compare as `imgtool pipeline`) over an input with every codec
// of a list, plus a JPEG quality sweep for the rate-distortion curve; and a short rendered
// animation coded by the sequence codec in its three modes.
#pragma once

#include <string>
#include <vector>

#include "apps/pipeline/codec_spec.hpp"
#include "apps/pipeline/pipeline.hpp"
#include "apps/pipeline/pipeline_input.hpp"
#include "apps/seq_report.hpp"
#include "color/core/error.hpp"

namespace imgtool::cli::demo_page {

struct PipelineRun {
    std::string id;     // for file names and anchors: "whitted-ray"
    std::string title;  // "Whitted scene, ray tracer"
    pipeline::PipelineInput input;
    std::vector<pipeline::CodecRecord> rows;   // decoded image and ΔE00 map kept
    std::vector<pipeline::CodecRecord> sweep;  // JPEG q10…q95 (images dropped)
    std::vector<int> sweep_qualities;
};

// The qualities of the rate-distortion sweep.
inline const std::vector<int> kSweepQualities = {10, 25, 50, 75, 85, 90, 95};

Result<PipelineRun> run_pipeline_in_memory(std::string id, std::string title,
                                           const pipeline::InputOptions& input,
                                           const std::vector<pipeline::CodecSpec>& codecs);

struct AnimationRun {
    std::string scene;
    int first = 0, last = 0, width = 0, height = 0;
    double render_s = 0;
    std::vector<Image> frames;              // 8-bit sRGB
    std::vector<SequenceReport> modes;      // lossless, open loop, closed loop
    std::uint64_t intra_lossless_bytes = 0; // every frame alone with the `lossless` preset
    int step = 8, keyframe_interval = 0;
};

// Renders frames first..last of a keyframed scene with the ray tracer at w×h and codes them.
Result<AnimationRun> run_animation(const std::string& scene, int first, int last, int width,
                                   int height, int step, int keyframe_interval);

}  // namespace imgtool::cli::demo_page
