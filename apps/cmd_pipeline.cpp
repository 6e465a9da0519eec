// imgtool pipeline INPUT [--renderer ray|raster] [--codecs LIST] [--json] [--out DIR]
//                        [--width W --height H] [--threads N]
// imgtool pipeline SCENE.json --frames A:B [--keyframe-interval K] [same options]
// An image file, or a scene rendered once, coded by every codec of LIST, decoded, compared with
// the input and timed (apps/pipeline/pipeline.hpp); one table or one JSON object. The reference
// codecs (turbojpeg:..., liq:...) come from the bench module (apps/pipeline/references.hpp).
// With --frames the scene's frames A..B are rendered once and coded by the sequence codec
// (seq:...) and, frame by frame, by the other codecs (apps/pipeline/frames.hpp); outputs
//   frames/frameNNNN.png   the renders (8-bit sRGB), NNNN the scene frame
//   <codec>.itc            a sequence codec's container (codec/lossless/FORMAT.md, kind 1)
//   <codec>/frameNNNN.EXT  another codec's coded frames
// The single-image outputs are in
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
#include "apps/pipeline/frames.hpp"
#include "apps/pipeline/frames_report.hpp"
#include "apps/pipeline/pipeline.hpp"
#include "apps/pipeline/pipeline_input.hpp"
#include "apps/pipeline/pipeline_report.hpp"
#include "apps/render_output.hpp"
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
    std::string frames;         // --frames A:B (empty: one image)
    int keyframe_interval = 8;  // --keyframe-interval K of the seq: codecs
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

std::string default_out(const PipelineArgs& args) {
    return args.out.empty() ? (fs::path("out") / "pipeline" / fs::path(args.input).stem()).string()
                            : args.out;
}

std::string frame_file(int frame) {
    std::string n = std::to_string(frame);
    if (n.size() < 4) n.insert(0, 4 - n.size(), '0');
    return "frame" + n;
}

// Writes every file of `bytes` (atomically, each on its own); on a failure the ones already
// written are removed, so a row has all of its files or none.
Status write_all(const std::vector<std::string>& paths,
                 const std::vector<std::vector<std::uint8_t>>& bytes) {
    std::vector<std::string> written;
    for (std::size_t i = 0; i < paths.size(); ++i) {
        if (Status st = write_file_atomic(paths[i], bytes[i]); !st) {
            std::error_code ec;
            for (const std::string& p : written) fs::remove(p, ec);
            return st;
        }
        written.push_back(paths[i]);
    }
    return Status::success();
}

// --frames A:B: render the frames once, write them, code them with every codec of the list.
int run_frames(const PipelineArgs& args, std::vector<pipeline::CodecSpec> specs, int first,
               int last) {
    pipeline::InputOptions io{args.input, args.renderer, args.width, args.height, args.threads};
    auto input = pipeline::render_frames(io, first, last);
    if (!input) return report(input.error());
    for (const std::string& n : input->notes) std::cerr << "imgtool: pipeline: note: " << n << "\n";

    pipeline::FramesReport rep;
    rep.input = args.input;
    rep.out_dir = default_out(args);
    rep.renderer = args.renderer;
    rep.source = input->source;
    rep.first = first;
    rep.last = last;
    rep.width = input->frames[0].width();
    rep.height = input->frames[0].height();
    rep.channels = input->frames[0].channels();
    rep.keyframe_interval = args.keyframe_interval;
    rep.render_s = input->render_s;
    const fs::path frames_dir = fs::path(rep.out_dir) / "frames";
    std::error_code ec;
    fs::create_directories(frames_dir, ec);
    if (ec)
        return report(make_error(ErrorKind::write_failed,
                                 "cannot create the folder: " + ec.message(), frames_dir.string()));
    for (int f = first; f <= last; ++f) {
        const std::string p = (frames_dir / (frame_file(f) + ".png")).string();
        if (Status st = save_image(p, input->frames[std::size_t(f - first)].view(), {}); !st) {
            for (const std::string& w : rep.frame_files) fs::remove(w, ec);
            return report(st.error());
        }
        rep.frame_files.push_back(p);
    }

    Progress progress("pipeline", specs.size());
    for (pipeline::CodecSpec& spec : specs) {
        progress.step(spec.text);
        const fs::path stem = fs::path(rep.out_dir) / spec.file_stem();
        pipeline::FramesRecord rec;
        std::vector<std::string> paths;
        if (spec.is_sequence()) {
            spec.sequence.keyframe_interval = args.keyframe_interval;
            rec = pipeline::run_sequence_codec(input->frames, first, spec);
            paths.push_back(stem.string() + rec.extension);
        } else {
            rec = pipeline::run_per_frame_codec(
                input->frames, first, pipeline::make_runner(spec, args.threads, rep.channels));
            for (int f = first; f <= last; ++f)
                paths.push_back((stem / (frame_file(f) + rec.extension)).string());
        }
        if (rec.ok()) {
            Status st = Status::success();
            if (!spec.is_sequence()) fs::create_directories(stem, ec);
            if (ec)
                st = make_error(ErrorKind::write_failed,
                                "cannot create the folder: " + ec.message(), stem.string());
            else
                st = write_all(paths, rec.coded);
            if (!st) {
                rec.error = st.error();
                rec.failed_stage = "write";
                paths.clear();
            }
        } else {
            paths.clear();
        }
        rec.coded.clear();  // written: keep the memory of one row at a time
        rep.rows.push_back(std::move(rec));
        rep.files.push_back(std::move(paths));
    }
    progress.done();

    if (args.json) {
        print_json(pipeline::frames_to_json(rep));
    } else {
        pipeline::print_frames_table(rep);
    }
    if (rep.failed() > 0) {
        std::cerr << "imgtool: pipeline: " << rep.failed() << " of " << rep.rows.size()
                  << " codecs failed (see their rows)\n";
        return kExitFailure;
    }
    return kExitOk;
}

struct Given {
    bool scene_options = false, codecs = false, keyframe_interval = false;
};

int run_pipeline(const PipelineArgs& args, const Given& given) {
    // Everything the command line decides is checked before anything is read or written.
    const bool frames = !args.frames.empty();
    auto specs = pipeline::parse_codec_list(
        frames && !given.codecs ? std::string(pipeline::kDefaultFrameCodecs) : args.codecs);
    if (!specs) return usage(specs.error().message);
    const bool scene = pipeline::is_scene_path(args.input);
    if (!scene && given.scene_options)
        return usage(
            "--renderer, --width and --height apply to scene inputs (.json), not to the image " +
            args.input);
    if (!frames) {
        for (const pipeline::CodecSpec& s : *specs)
            if (s.is_sequence())
                return usage("codec '" + s.text +
                             "' codes a frame sequence: it needs --frames A:B with a scene "
                             "(.json), e.g. --frames 0:7");
        if (given.keyframe_interval)
            return usage("--keyframe-interval applies to the seq: codecs of --frames A:B");
    } else {
        if (!scene)
            return usage("--frames renders frames of a scene (.json), not of the image " +
                         args.input);
        auto span = parse_frame_span(args.frames);
        if (!span) return usage(span.error().message);
        return run_frames(args, std::move(*specs), span->first, span->second);
    }

    pipeline::InputOptions io{args.input, args.renderer, args.width, args.height, args.threads};
    auto input = pipeline::prepare_input(io);
    if (!input) return report(input.error());
    for (const std::string& n : input->notes) std::cerr << "imgtool: pipeline: note: " << n << "\n";

    pipeline::PipelineReport rep;
    rep.input = args.input;
    rep.out_dir = default_out(args);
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
        "Code an image, a rendered scene or its frames with a list of codecs: size, PSNR, SSIM, "
        "ΔE00, time, error maps",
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
            auto* codecs =
                sub.add_option("--codecs", args->codecs,
                               "Comma-separated codecs (syntax below); with --frames the default "
                               "is " +
                                   std::string(pipeline::kDefaultFrameCodecs))
                    ->capture_default_str();
            sub.add_option("--frames", args->frames,
                           "Scenes: render frames A..B (A:B, inclusive) once and code them: the "
                           "seq: codecs as one sequence, the others frame by frame");
            auto* interval =
                sub.add_option("--keyframe-interval", args->keyframe_interval,
                               "With --frames: the seq: codecs' keyframe every K frames (from A)")
                    ->check(CLI::Range(1, 65535))
                    ->capture_default_str();
            sub.add_flag("--json", args->json,
                         "Print one JSON object with the rows instead of the table");
            sub.add_option(
                "--out", args->out,
                "Output folder (default out/pipeline/<input stem>/): coded files, decoded PNGs, "
                "error maps, the render's EXR; with --frames frames/frameNNNN.png and the coded "
                "sequences");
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
                 "jpeg:q90:444:optimize,quantize:16:octree:bayer8 --json",
                 "imgtool pipeline photo.png --codecs "
                 "jpeg:q75,turbojpeg:q75,quantize:256,liq:256:s1",
                 "imgtool pipeline data/scenes/animation.json --frames 0:7 --codecs "
                 "seq:lossless,seq:closed:8,seq:open:8,jpeg:q75",
                 "imgtool pipeline data/scenes/bounce.json --frames 0:15 --renderer raster "
                 "--keyframe-interval 4 --json"});
            sub.footer("\nCodecs (--codecs):\n" + pipeline::codec_syntax() +
                       "\nWith --frames: per codec the total bytes, bpp, PSNR of all frames and "
                       "its per-frame range, max |error|, times and, for seq: codecs, the bytes "
                       "of every frame alone; per frame bytes, max |error| and PSNR; the closed "
                       "loop's bound floor(STEP/2) checked on every frame and the open loop's "
                       "drift between keyframes.\n"
                       "\nExit codes: 0 every codec ran; 1 the input failed, or a codec failed "
                       "(its row says "
                       "why; the others still run); 2 usage error.\n" +
                       sub.get_footer());
            return [args, renderer, width, height, codecs, interval] {
                Given given;
                given.scene_options = renderer->count() + width->count() + height->count() > 0;
                given.codecs = codecs->count() > 0;
                given.keyframe_interval = interval->count() > 0;
                return run_pipeline(*args, given);
            };
        }};
}

}  // namespace imgtool::cli
