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

Result<PipelineInput> render_input_scene(const InputOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    auto desc = render::load_scene(o.path);
    if (!desc) return desc.error();
    auto scene = render::scene_at_frame(*desc, 0);
    if (!scene) return with_path(scene.error(), o.path);
    PipelineInput in;
    in.scene = true;
    render::RenderResult film;
    if (o.renderer == "raster") {
        render::raster::SceneRasterOptions ro;
        ro.width = o.width;
        ro.height = o.height;
        ro.threads = o.threads;
        auto r = render::raster::render_scene_raster(*scene, ro);
        if (!r) return with_path(r.error(), o.path);
        in.notes = r->notes;
        film.width = r->width;
        film.height = r->height;
        film.rgb = std::move(r->rgb);
        in.source = "rasterizer (Gouraud, course lighting)";
    } else {
        render::RenderOptions ro;
        ro.width = o.width;
        ro.height = o.height;
        ro.threads = o.threads;
        cli::Progress progress("render", 0);
        std::mutex mu;
        ro.progress = [&](int done, int total) {
            std::lock_guard<std::mutex> lock(mu);
            progress.step(std::to_string(done) + "/" + std::to_string(total) + " tiles");
        };
        auto r = render::render(*scene, ro);
        progress.done();
        if (!r) return with_path(r.error(), o.path);
        film = std::move(*r);
        in.source = "ray tracer (centre sampling, 1 spp)";
    }
    auto srgb = render::to_srgb8(film);  // as `imgtool render` writes PNG
    if (!srgb) return srgb.error();
    auto linear = render::to_linear_float(film);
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
