// Reading or rendering the pipeline's input (see pipeline_input.hpp).
#include "apps/pipeline/pipeline_input.hpp"

#include <chrono>
#include <mutex>

#include "apps/cli.hpp"
#include "apps/image_formats.hpp"
#include "color/core/file_io.hpp"
#include "color/image_difference.hpp"
#include "quantize/palette.hpp"
#include "render/raster/scene_renderer.hpp"
#include "render/ray/tracer.hpp"
#include "render/scene/scene_json.hpp"

namespace imgtool::pipeline {

namespace {

Error with_path(Error e, const std::string& path) {
    if (e.path.empty()) e.path = path;
    return e;
}

Result<PipelineInput> read_input_image(const InputOptions& o) {
    auto img = cli::load_image(o.path);
    if (!img) return img.error();
    PipelineInput in;
    in.source = std::to_string(img->width()) + "x" + std::to_string(img->height()) + " " +
                std::string(layout_name(img->channels())) + " " +
                std::string(to_string(img->type())) + " " +
                std::string(to_string(img->color_space()));
    auto srgb8 = color::image_in_space(img->view(), "srgb8", "srgb");
    if (!srgb8) return with_path(srgb8.error(), o.path);
    auto rgb = quantize::to_rgb8(srgb8->view());
    if (!rgb) return with_path(rgb.error(), o.path);
    rgb->set_color_space(ColorSpace::srgb);
    in.reference = std::move(*rgb);
    return in;
}

// One frame of a loaded scene by the chosen renderer, with the defaults of `imgtool render`;
// `tiles` shows the ray tracer's tile progress (the single-image input; frames show frames).
Result<render::RenderResult> render_one(const render::Scene& scene, const InputOptions& o,
                                        bool tiles, PipelineInput& in) {
    render::RenderResult film;
    if (o.renderer == "raster") {
        render::raster::SceneRasterOptions ro;
        ro.width = o.width;
        ro.height = o.height;
        ro.threads = o.threads;
        auto r = render::raster::render_scene_raster(scene, ro);
        if (!r) return with_path(r.error(), o.path);
        in.notes = r->notes;
        film.width = r->width;
        film.height = r->height;
        film.rgb = std::move(r->rgb);
        in.source = "rasterizer (Gouraud, course lighting)";
        return film;
    }
    render::RenderOptions ro;
    ro.width = o.width;
    ro.height = o.height;
    ro.threads = o.threads;
    cli::Progress progress("render", 0);
    std::mutex mu;
    if (tiles)
        ro.progress = [&](int done, int total) {
            std::lock_guard<std::mutex> lock(mu);
            progress.step(std::to_string(done) + "/" + std::to_string(total) + " tiles");
        };
    auto r = render::render(scene, ro);
    progress.done();
    if (!r) return with_path(r.error(), o.path);
    in.source = "ray tracer (centre sampling, 1 spp)";
    return std::move(*r);
}

Result<PipelineInput> render_input_scene(const InputOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    auto desc = render::load_scene(o.path);
    if (!desc) return desc.error();
    auto scene = render::scene_at_frame(*desc, 0);
    if (!scene) return with_path(scene.error(), o.path);
    PipelineInput in;
    in.scene = true;
    auto film = render_one(*scene, o, true, in);
    if (!film) return film.error();
    auto srgb = render::to_srgb8(*film);  // as `imgtool render` writes PNG
    if (!srgb) return srgb.error();
    auto linear = render::to_linear_float(*film);
    if (!linear) return linear.error();
    in.reference = std::move(*srgb);
    in.linear = std::move(*linear);
    in.render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return in;
}

}  // namespace

bool is_scene_path(const std::string& path) { return file_extension(path) == "json"; }

Result<PipelineInput> prepare_input(const InputOptions& options) {
    return is_scene_path(options.path) ? render_input_scene(options) : read_input_image(options);
}

}  // namespace imgtool::pipeline

namespace imgtool::pipeline {

Result<FramesInput> render_frames(const InputOptions& o, int first, int last) {
    const auto t0 = std::chrono::steady_clock::now();
    auto desc = render::load_scene(o.path);
    if (!desc) return desc.error();
    if (first < 0 || last < first || last > desc->frames - 1)
        return make_error(ErrorKind::invalid_argument,
                          "--frames " + std::to_string(first) + ":" + std::to_string(last) +
                              " goes past the scene's frames 0.." +
                              std::to_string(desc->frames - 1),
                          o.path);
    FramesInput out;
    out.first = first;
    out.last = last;
    cli::Progress progress("pipeline: render", std::size_t(last - first + 1));
    for (int f = first; f <= last; ++f) {
        progress.step("frame " + std::to_string(f));
        auto scene = render::scene_at_frame(*desc, f);
        if (!scene) return with_path(scene.error(), o.path);
        PipelineInput in;
        auto film = render_one(*scene, o, false, in);
        if (!film) return film.error();
        auto srgb = render::to_srgb8(*film);  // as `imgtool render` writes PNG
        if (!srgb) return srgb.error();
        out.frames.push_back(std::move(*srgb));
        out.source = in.source;
        if (f == first) out.notes = in.notes;
    }
    progress.done();
    out.render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace imgtool::pipeline
