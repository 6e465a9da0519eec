// imgtool pipeline INPUT [--renderer ray|raster] [--codecs LIST] [--json] [--out DIR]
//                        [--width W --height H] [--threads N]
// An image file, or a scene rendered once, coded by every codec of LIST, decoded, compared with
// the input and timed (apps/pipeline/pipeline.hpp); one table or one JSON object. Outputs in
// OUT (default out/pipeline/<input stem>/), each written atomically (temporary file + rename,
// color/core/file_io.hpp and image_io.hpp):
//   <codec>.<ext>          the coded file (':' of the codec name replaced by '-'): .jpg, .itc,
//                          .png (libpng, or paletted for quantize), .rgb565 (packed words)
//   <codec>.decoded.png    the decoded image, 8-bit sRGB
//   <codec>.error.png      the ΔE00 heat map (apps/pipeline/error_map.hpp, scale in README)
//   error-map-legend.png   the ramp of the heat maps
//   render.exr, render.png scenes: the linear float render and its 8-bit sRGB conversion
// Exit codes: 2 usage error (unknown codec, with the valid syntax; scene options for an image)
// before anything is read or written; 1 when the input cannot be read or rendered, or when any
// codec failed — its row says why, the other rows still run and are printed, and a failed row
// leaves none of its files from this run behind; 0 otherwise.
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/cli.hpp"
#include "apps/image_formats.hpp"
#include "apps/pipeline/codec_spec.hpp"
#include "apps/pipeline/command.hpp"
#include "apps/pipeline/error_map.hpp"
#include "apps/pipeline/pipeline.hpp"
#include "apps/pipeline/pipeline_input.hpp"
#include "apps/pipeline/pipeline_report.hpp"
#include "color/core/file_io.hpp"

namespace imgtool::cli {

namespace {

namespace fs = std::filesystem;

struct PipelineArgs {
    std::string input, out;
    std::string renderer = "ray";
    std::string codecs = pipeline::kDefaultCodecs;
    int width = 0, height = 0, threads = 0;
    bool json = false;
};

int usage(std::string message) {
    while (!message.empty() && message.back() == '\n') message.pop_back();
    std::cerr << "imgtool: pipeline: " << message << "\n";
    return kExitUsage;
}

// The three files of a row; on a failure the ones already written by this run are removed, so
// a row has all of its outputs or none.
Status write_row(const std::string& dir, const pipeline::CodecSpec& spec,
                 pipeline::CodecRecord& rec, pipeline::RowFiles& files) {
    const std::string stem = (fs::path(dir) / spec.file_stem()).string();
    std::vector<std::string> written;
    auto undo = [&](Error e) {
        std::error_code ec;
        for (const std::string& p : written) fs::remove(p, ec);
        return e;
    };
    const std::string coded = stem + rec.extension;
    if (Status st = write_file_atomic(coded, rec.coded); !st) return undo(st.error());
    written.push_back(coded);
    const std::string decoded = stem + ".decoded.png";
    if (Status st = save_image(decoded, rec.decoded.view(), {}); !st) return undo(st.error());
    written.push_back(decoded);
    auto heat = pipeline::error_heat_image(rec.delta_e_map.view());
    if (!heat) return undo(heat.error());
    const std::string map = stem + ".error.png";
    if (Status st = save_image(map, heat->view(), {}); !st) return undo(st.error());
    files = {coded, decoded, map};
    return Status::success();
}

int run_pipeline(const PipelineArgs& args, bool scene_options_given) {
    // Everything the command line decides is checked before anything is read or written.
    auto specs = pipeline::parse_codec_list(args.codecs);
    if (!specs) return usage(specs.error().message);
    const bool scene = pipeline::is_scene_path(args.input);
    if (!scene && scene_options_given)
        return usage(
            "--renderer, --width and --height apply to scene inputs (.json), not to the image " +
            args.input);

    pipeline::InputOptions io{args.input, args.renderer, args.width, args.height, args.threads};
    auto input = pipeline::prepare_input(io);
    if (!input) return report(input.error());
    for (const std::string& n : input->notes) std::cerr << "imgtool: pipeline: note: " << n << "\n";

    pipeline::PipelineReport rep;
    rep.input = args.input;
    rep.out_dir = args.out.empty()
                      ? (fs::path("out") / "pipeline" / fs::path(args.input).stem()).string()
                      : args.out;
    rep.scene = scene;
    rep.renderer = scene ? args.renderer : "";
    rep.source = input->source;
    rep.width = input->reference.width();
    rep.height = input->reference.height();
    rep.channels = input->reference.channels();
    rep.render_s = input->render_s;
    std::error_code ec;
    fs::create_directories(rep.out_dir, ec);
    if (ec)
        return report(make_error(ErrorKind::write_failed,
                                 "cannot create the folder: " + ec.message(), rep.out_dir));
    if (scene) {
        rep.render_exr = (fs::path(rep.out_dir) / "render.exr").string();
        rep.render_png = (fs::path(rep.out_dir) / "render.png").string();
        if (Status st = save_image(rep.render_exr, input->linear.view(), {}); !st)
            return report(st.error());
        if (Status st = save_image(rep.render_png, input->reference.view(), {}); !st)
            return report(st.error());
    }

    const ConstImageView ref = input->reference.view();
    Progress progress("pipeline", specs->size());
    for (const pipeline::CodecSpec& spec : *specs) {
        progress.step(spec.text);
        pipeline::CodecRecord rec =
            pipeline::run_codec(ref, pipeline::make_runner(spec, args.threads, ref.channels()));
        pipeline::RowFiles files;
        if (rec.ok()) {
            if (Status st = write_row(rep.out_dir, spec, rec, files); !st) {
                rec.error = st.error();
                rec.failed_stage = "write";
            }
        }
        rec.decoded = Image();  // the images are written; keep the memory of one row at a time
        rec.delta_e_map = Image();
        rep.rows.push_back(std::move(rec));
        rep.files.push_back(std::move(files));
    }
    progress.done();
    if (rep.failed() < int(rep.rows.size())) {
        rep.legend = (fs::path(rep.out_dir) / "error-map-legend.png").string();
        auto legend = pipeline::error_ramp_legend();
        Status st = legend ? save_image(rep.legend, legend->view(), {}) : Status(legend.error());
        if (!st) {
            warn("pipeline: the legend was not written: " + st.error().describe());
            rep.legend.clear();
        }
    }

    if (args.json) {
        print_json(pipeline::to_json(rep));
    } else {
        pipeline::print_table(rep);
    }
    if (rep.failed() > 0) {
        std::cerr << "imgtool: pipeline: " << rep.failed() << " of " << rep.rows.size()
                  << " codecs failed (see their rows)\n";
        return kExitFailure;
    }
    return kExitOk;
}

}  // namespace

Subcommand pipeline_command() {
    return {
        "pipeline",
        "Code an image (or a rendered scene) with a list of codecs: size, PSNR, SSIM, ΔE00, time, "
        "error maps",
        [](CLI::App& sub) -> std::function<int()> {
            auto args = std::make_shared<PipelineArgs>();
            sub.add_option("INPUT", args->input,
                           "Scene (.json, rendered once) or image: " + read_formats_help())
                ->required();
            auto* renderer =
                sub.add_option("--renderer", args->renderer,
                               "Scenes: ray (the Whitted ray tracer) or raster (the rasterizer)")
                    ->check(CLI::IsMember({"ray", "raster"}))
                    ->capture_default_str();
            sub.add_option("--codecs", args->codecs, "Comma-separated codecs (syntax below)")
                ->capture_default_str();
            sub.add_flag("--json", args->json,
                         "Print one JSON object with the rows instead of the table");
            sub.add_option(
                "--out", args->out,
                "Output folder (default out/pipeline/<input stem>/): coded files, decoded PNGs, "
                "error maps, the render's EXR");
            auto* width = sub.add_option("--width", args->width,
                                         "Scenes: image width (default: the camera's)")
                              ->check(CLI::Range(1, 16384));
            auto* height = sub.add_option("--height", args->height,
                                          "Scenes: image height (default: the camera's)")
                               ->check(CLI::Range(1, 16384));
            sub.add_option("--threads", args->threads,
                           "Render and quantizer threads (0: all cores)")
                ->check(CLI::Range(0, 1024))
                ->capture_default_str();
            set_examples(
                sub,
                {"imgtool pipeline data/images/kodim01.png",
                 "imgtool pipeline data/scenes/whitted.json --width 320 --height 240",
                 "imgtool pipeline data/scenes/bunny.json --renderer raster --codecs jpeg:q50,png",
                 "imgtool pipeline photo.png --codecs "
                 "jpeg:q90:444:optimize,quantize:16:octree:bayer8 --json"});
            sub.footer("\nCodecs (--codecs):\n" + pipeline::codec_syntax() +
                       "\nExit codes: 0 every codec ran; 1 the input failed, or a codec failed "
                       "(its row says "
                       "why; the others still run); 2 usage error.\n" +
                       sub.get_footer());
            return [args, renderer, width, height] {
                const bool scene_options = renderer->count() + width->count() + height->count() > 0;
                return run_pipeline(*args, scene_options);
            };
        }};
}

}  // namespace imgtool::cli
