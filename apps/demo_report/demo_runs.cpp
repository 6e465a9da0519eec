#include "apps/demo_report/demo_runs.hpp"

#include <chrono>

#include "codec/lossless/chain.hpp"
#include "render/ray/tracer.hpp"
#include "render/scene/scene_json.hpp"

namespace imgtool::cli::demo_page {

Result<PipelineRun> run_pipeline_in_memory(std::string id, std::string title,
                                           const pipeline::InputOptions& input,
                                           const std::vector<pipeline::CodecSpec>& codecs) {
    PipelineRun run;
    run.id = std::move(id);
    run.title = std::move(title);
    auto in = pipeline::prepare_input(input);
    if (!in) return in.error();
    run.input = std::move(*in);
    const ConstImageView ref = run.input.reference.view();
    for (const pipeline::CodecSpec& spec : codecs)
        run.rows.push_back(pipeline::run_codec(ref, pipeline::make_runner(spec, input.threads, ref.channels())));
    // The sweep for the rate-distortion curve: the same encoder at several qualities.
    run.sweep_qualities = kSweepQualities;
    for (int q : kSweepQualities) {
        auto spec = pipeline::parse_codec_spec("jpeg:q" + std::to_string(q));
        if (!spec) return spec.error();
        pipeline::CodecRecord rec =
            pipeline::run_codec(ref, pipeline::make_runner(*spec, input.threads, ref.channels()), false);
        rec.decoded = Image();
        run.sweep.push_back(std::move(rec));
    }
    return run;
}

Result<AnimationRun> run_animation(const std::string& scene, int first, int last, int width,
                                   int height, int step, int keyframe_interval) {
    AnimationRun run;
    run.scene = scene;
    run.first = first;
    run.last = last;
    run.width = width;
    run.height = height;
    run.step = step;
    run.keyframe_interval = keyframe_interval;
    auto desc = render::load_scene(scene);
    if (!desc) return desc.error();
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = first; f <= last; ++f) {
        auto sc = render::scene_at_frame(*desc, f);
        if (!sc) return sc.error();
        render::RenderOptions ro;
        ro.width = width;
        ro.height = height;
        auto r = render::render(*sc, ro);
        if (!r) return r.error();
        auto rgb = render::to_srgb8(*r);
        if (!rgb) return rgb.error();
        run.frames.push_back(std::move(*rgb));
    }
    run.render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (codec::TemporalMode mode :
         {codec::TemporalMode::lossless, codec::TemporalMode::open_loop, codec::TemporalMode::closed_loop}) {
        codec::SequenceOptions o;
        o.mode = mode;
        o.step = step;
        o.keyframe_interval = keyframe_interval;
        auto r = analyse_sequence(run.frames, o);
        if (!r) return r.error();
        run.modes.push_back(std::move(*r));
    }
    for (const Image& f : run.frames) {
        auto enc = codec::encode_lossless(f.view());
        if (!enc) return enc.error();
        run.intra_lossless_bytes += enc->payload.size();
    }
    return run;
}

}  // namespace imgtool::cli::demo_page
