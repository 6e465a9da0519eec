// imgtool render SCENE.json -o OUT.{png,exr} ...: the Whitted ray tracer of render/ on a JSON
// scene (render/scene/SCENE.md). PNG output is 8-bit sRGB; EXR output is linear, with optional AOV
// channels (depth, normal, albedo). --stats prints counters and timings as JSON (stdout or a
// file); --json prints a one-object summary. --frames A:B renders an animation, one file per
// frame from an -o pattern with one %d / %04d (the scene loaded once).
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "apps/cli.hpp"
#include "apps/image_formats.hpp"
#include "apps/render_output.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_io.hpp"
#include "render/scene/scene_json.hpp"
#include "render/raster/scene_renderer.hpp"
#include "render/raster/simd.hpp"
#include "render/raster/vector_output.hpp"
#include "render/ray/tracer.hpp"

namespace imgtool::cli {

namespace {

struct RenderArgs {
    std::string scene, output, format;
    std::string renderer = "ray";
    int width = 0, height = 0, spp = 1, max_depth = -1, threads = 0;
    std::string aa = "center";
    std::string accel = "auto";
    std::vector<std::string> aov;
    std::string stats_file;
    bool stats = false;
    bool json = false;
    double frame = 0;
    double adaptive_threshold = -1;  // the mode's default
    int adaptive_levels = 3;
    std::uint64_t seed = 0;
    bool no_packets = false;
    bool shadow_cache = false;
    bool shadow_packets = false;
    bool flatten = false;
    // --renderer raster
    std::string shading = "gouraud";
    std::string lighting = "course";
    int msaa = 1;
    int accum = 1;        // accumulation passes (jittered AA, depth of field, motion blur)
    std::string shutter;  // A:B frames of the motion-blur shutter
    std::string vector, vector_style = "fill";  // --vector OUT.svg|OUT.eps (run_render_vector)
    std::string frames;  // --frames A:B: every frame A..B, -o a pattern with one %d / %0Nd
    std::string shard;   // --shard I/N with --frames: only frames A + I, A + I + N, …
};

// "A:B" with two finite numbers, A < B.
bool parse_frame_range(const std::string& text, double& a, double& b) {
    const auto colon = text.find(':');
    if (colon == std::string::npos) return false;
    char* end = nullptr;
    a = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + colon) return false;
    b = std::strtod(text.c_str() + colon + 1, &end);
    return *end == 0 && end != text.c_str() + colon + 1 && std::isfinite(a) && std::isfinite(b) && a < b;
}

// Writes the linear RGB render to `output` (EXR/HDR linear float, other formats 8-bit sRGB).
Status write_render(const std::string& output, const WriteRequest& out, bool linear, int width,
                    int height, std::vector<float> rgb) {
    render::RenderResult film;
    film.width = width;
    film.height = height;
    film.rgb = std::move(rgb);
    auto img = linear ? render::to_linear_float(film) : render::to_srgb8(film);
    if (!img) return img.error();
    return save_image(output, img->view(), out);
}


// --stats FILE writes the statistics atomically; --stats alone or --json prints them.
int emit_stats(const nlohmann::json& stats, const RenderArgs& args, bool stats_given) {
    if (stats_given && !args.stats_file.empty()) {
        std::string text = stats.dump(2) + "\n";
        if (auto s = write_file_atomic(args.stats_file,
                                       {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
            !s)
            return report(s.error());
    }
    if (args.json || (stats_given && args.stats_file.empty())) print_json(stats);
    return kExitOk;
}

int run_render(const RenderArgs& args, bool stats_given, const render::SceneDesc* loaded = nullptr) {
    using Clock = std::chrono::steady_clock;
    WriteRequest out;
    out.format = args.format;
    auto format = output_format(args.output, out);
    if (!format) return report(format.error());
    // Float formats get the linear render, every other format 8-bit sRGB.
    const bool linear = *format == "exr" || *format == "openexr" || *format == "hdr";
    const std::string ext = linear && (*format == "exr" || *format == "openexr") ? ".exr" : "";
    AovSelection aovs;
    for (const std::string& a : args.aov) {
        if (a == "depth") aovs.depth = true;
        else if (a == "normal") aovs.normal = true;
        else if (a == "albedo") aovs.albedo = true;
        else {
            std::cerr << "imgtool: render: unknown AOV '" << a << "' (depth, normal, albedo)\n";
            return kExitUsage;
        }
    }
    if (aovs.any() && ext != ".exr") {
        std::cerr << "imgtool: render: --aov needs an .exr output (extra channels)\n";
        return kExitUsage;
    }
    const auto t0 = Clock::now();
    std::optional<render::SceneDesc> own;  // when the caller has not loaded the scene (--frames has)
    if (!loaded) {
        auto d = render::load_scene(args.scene);
        if (!d) return report(d.error());
        own = std::move(*d);
    }
    const render::SceneDesc* desc = loaded ? loaded : &*own;
    if (args.frame < 0 || args.frame > desc->frames - 1) {
        return report(make_error(ErrorKind::invalid_argument,
                                 "--frame " + std::to_string(args.frame) + " is outside 0.." +
                                     std::to_string(desc->frames - 1),
                                 args.scene));
    }
    // The ray tracer keeps instanced meshes in their own space (two-level BVH); the
    // rasterizer draws world-space triangles.
    render::FlattenOptions flat;
    flat.instance_meshes = args.renderer != "raster" && !args.flatten;
    auto scene = render::scene_at_frame(*desc, args.frame, flat);
    if (!scene) {
        Error e = scene.error();
        e.path = args.scene;
        return report(e);
    }
    const double load_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (args.renderer == "raster") {
        if (aovs.any()) {
            std::cerr << "imgtool: render: --aov is a ray-tracer output (use --renderer ray)\n";
            return kExitUsage;
        }
        render::raster::SceneRasterOptions ro;
        ro.width = args.width;
        ro.height = args.height;
        ro.threads = args.threads;
        ro.msaa = args.msaa;
        ro.shading = args.shading == "flat"    ? render::raster::Shading::flat
                     : args.shading == "phong" ? render::raster::Shading::phong
                                               : render::raster::Shading::gouraud;
        ro.lighting = args.lighting == "gl" ? render::raster::SpecularModel::gl
                                            : render::raster::SpecularModel::course;
        render::raster::AccumOptions acc;
        acc.passes = args.accum;
        if (!args.shutter.empty()) {
            // --shutter A:B, frames with A < B inside the scene's frame range.
            if (!parse_frame_range(args.shutter, acc.shutter_open, acc.shutter_close) ||
                acc.shutter_open < 0 || acc.shutter_close > desc->frames - 1) {
                std::cerr << "imgtool: render: --shutter expects A:B with 0 <= A < B <= "
                          << desc->frames - 1 << " (frames of the scene), got '" << args.shutter << "'\n";
                return kExitUsage;
            }
            if (args.accum < 2) {
                std::cerr << "imgtool: render: --shutter needs --accum N (N >= 2 passes over the interval)\n";
                return kExitUsage;
            }
        }
        auto rr = args.accum > 1 ? render::raster::render_scene_raster_accum(*desc, args.frame, ro, acc)
                                 : render::raster::render_scene_raster(*scene, ro);
        if (!rr) {
            Error e = rr.error();
            e.path = args.scene;
            return report(e);
        }
        for (const std::string& n : rr->notes) std::cerr << "imgtool: render: note: " << n << "\n";
        nlohmann::json stats = raster_stats_json(*rr);
        stats["times_s"]["load"] = load_s;
        const auto tw = Clock::now();
        if (Status st = write_render(args.output, out, linear, rr->width, rr->height, std::move(rr->rgb)); !st)
            return report(st.error());
        stats["times_s"]["write"] = std::chrono::duration<double>(Clock::now() - tw).count();
        stats["scene"] = args.scene;
        stats["output"] = args.output;
        stats["shading"] = args.shading;
        stats["lighting"] = args.lighting;
        stats["msaa"] = args.msaa;
        stats["accum_passes"] = rr->passes;
        if (!args.shutter.empty()) stats["shutter"] = args.shutter;
        stats["frame"] = args.frame;
        return emit_stats(stats, args, stats_given);
    }

    render::RenderOptions o;
    o.width = args.width;
    o.height = args.height;
    o.spp = args.spp;
    o.aa = *render::parse_aa_mode(args.aa);
    o.max_depth = args.max_depth;
    o.threads = args.threads;
    o.aov = aovs.any();
    o.frame = int(args.frame);
    o.seed = args.seed;
    o.packets = !args.no_packets;
    o.shadow_cache = args.shadow_cache;
    o.shadow_packets = args.shadow_packets;
    o.adaptive_threshold = args.adaptive_threshold;
    o.adaptive_levels = args.adaptive_levels;
    o.accel = args.accel == "none"     ? render::AccelChoice::none
              : args.accel == "bvh"    ? render::AccelChoice::bvh
              : args.accel == "octree" ? render::AccelChoice::octree
                                       : render::AccelChoice::automatic;
    Progress progress("render", 0);
    std::mutex mu;
    o.progress = [&](int done, int total) {
        std::lock_guard<std::mutex> lock(mu);
        progress.step(std::to_string(done) + "/" + std::to_string(total) + " tiles");
    };
    auto result = render::render(*scene, o);
    progress.done();
    if (!result) {
        Error e = result.error();
        e.path = args.scene;
        return report(e);
    }
    result->times.load_s = load_s;
    const auto tw = Clock::now();
    Status st;
    if (linear) {
        if (aovs.any()) {
            st = write_exr_with_aovs(args.output, *result, aovs);
        } else {
            auto img = render::to_linear_float(*result);
            if (!img) return report(img.error());
            st = save_image(args.output, img->view(), out);
        }
    } else {
        auto img = render::to_srgb8(*result);
        if (!img) return report(img.error());
        st = save_image(args.output, img->view(), out);
    }
    if (!st) return report(st.error());
    result->times.write_s = std::chrono::duration<double>(Clock::now() - tw).count();

    nlohmann::json stats = render_stats_json(*result);
    stats["scene"] = args.scene;
    stats["output"] = args.output;
    stats["aa"] = args.aa;
    stats["spp"] = args.spp;
    stats["frame"] = args.frame;
    return emit_stats(stats, args, stats_given);
}

// --vector OUT.svg|OUT.eps (issue 14): the rasterizer's clipped, projected primitives (feedback
// mode) written as SVG or EPS by render/raster/vector_output.hpp — wireframe or flat polygons in
// painter's order — then the image of -o, if given, as usual. Usage errors (no output, --vector
// without --renderer raster, an extension other than .svg/.eps) are exit code 2 with nothing
// written; the summary (elements written, painter's-order statistics) goes to stderr.
int run_render_vector(const RenderArgs& args, bool stats_given) {
    namespace rr = render::raster;
    auto usage = [](const std::string& m) {
        std::cerr << "imgtool: render: " << m << "\n";
        return kExitUsage;
    };
    if (args.vector.empty()) return usage("an output is required: -o OUT.png|OUT.exr and/or --vector OUT.svg|OUT.eps");
    if (args.renderer != "raster")
        return usage("--vector needs --renderer raster (it writes the rasterizer's projected primitives)");
    const auto format = rr::vector_format_for_path(args.vector);
    if (!format) return usage("--vector '" + args.vector + "': the file name must end in .svg or .eps");
    if (!args.aov.empty()) return usage("--aov is a ray-tracer output (use --renderer ray)");
    if (!args.output.empty()) {  // -o is checked before anything is written
        WriteRequest out;
        out.format = args.format;
        if (auto f = output_format(args.output, out); !f) return report(f.error());
    }
    auto desc = render::load_scene(args.scene);
    if (!desc) return report(desc.error());
    if (args.frame < 0 || args.frame > desc->frames - 1)
        return report(make_error(ErrorKind::invalid_argument,
                                 "--frame " + std::to_string(args.frame) + " is outside 0.." +
                                     std::to_string(desc->frames - 1), args.scene));
    auto scene = render::scene_at_frame(*desc, args.frame);
    if (!scene) {
        Error e = scene.error();
        e.path = args.scene;
        return report(e);
    }
    std::vector<rr::FeedbackPrimitive> prims;
    rr::SceneRasterOptions ro;
    ro.width = args.width;
    ro.height = args.height;
    ro.threads = args.threads;
    ro.shading = args.shading == "flat" ? rr::Shading::flat : rr::Shading::gouraud;  // phong: per vertex here
    ro.lighting = args.lighting == "gl" ? rr::SpecularModel::gl : rr::SpecularModel::course;
    ro.feedback = &prims;
    auto drawn = rr::render_scene_raster(*scene, ro);
    if (!drawn) {
        Error e = drawn.error();
        e.path = args.scene;
        return report(e);
    }
    if (args.output.empty())  // else run_render says them
        for (const std::string& n : drawn->notes) std::cerr << "imgtool: render: note: " << n << "\n";
    rr::VectorOptions vo;
    vo.width_px = drawn->width;
    vo.height_px = drawn->height;
    vo.style = *rr::parse_vector_style(args.vector_style);
    vo.background_linear = rr::Vec3f{float(scene->background.x), float(scene->background.y), float(scene->background.z)};
    vo.title = std::filesystem::path(args.scene).filename().string();
    auto doc = rr::write_vector(*format, prims, vo);
    if (!doc) return report(doc.error());
    if (Status st = write_file_atomic(args.vector, {reinterpret_cast<const std::uint8_t*>(doc->text.data()), doc->text.size()});
        !st)
        return report(st.error());
    const rr::VectorStats& vs = doc->stats;
    std::cerr << "imgtool: render: wrote " << args.vector << " (" << doc->text.size() << " bytes): " << vs.polygons
              << " polygons, " << vs.lines << " lines, " << vs.points << " points";
    if (vo.style == rr::VectorStyle::fill)
        std::cerr << "; painter's order: " << vs.painter.depth_sort_wrong << " pairs misordered by the depth sort, "
                  << vs.painter.split_intersecting << " splits of intersecting and " << vs.painter.split_cyclic
                  << " of cyclically overlapping triangles, " << vs.painter.unresolved_pairs << " unresolved";
    std::cerr << "\n";
    for (const render::Material& m : scene->materials)
        if (m.texture >= 0) {
            std::cerr << "imgtool: render: note: textures are not in the vector file (they apply per fragment)\n";
            break;
        }
    if (!args.output.empty()) {
        RenderArgs image = args;
        image.vector.clear();
        return run_render(image, stats_given);
    }
    if (!stats_given && !args.json) return kExitOk;
    const rr::PainterStats& ps = vs.painter;
    nlohmann::json stats = {{"renderer", "raster"}, {"scene", args.scene}, {"vector", args.vector},
                            {"style", args.vector_style}, {"width", drawn->width}, {"height", drawn->height},
                            {"bytes", doc->text.size()}, {"polygons", vs.polygons}, {"lines", vs.lines},
                            {"points", vs.points},
                            {"painter", {{"triangles_in", ps.triangles_in}, {"degenerate", ps.degenerate},
                                         {"overlapping_pairs", ps.overlapping_pairs},
                                         {"depth_sort_wrong", ps.depth_sort_wrong},
                                         {"split_intersecting", ps.split_intersecting},
                                         {"split_cyclic", ps.split_cyclic}, {"cycles", ps.cycles},
                                         {"unresolved_pairs", ps.unresolved_pairs}}}};
    return emit_stats(stats, args, stats_given);
}

// The file name of frame f from a pattern with one printf integer conversion (%d, %5d, %04d);
// empty when the pattern has none, several, or another conversion ("%%" is a literal %).
std::string frame_path(const std::string& pattern, int f) {
    std::string out;
    int conversions = 0;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') {
            out += pattern[i];
            continue;
        }
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            out += '%';
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        const bool zero = j < pattern.size() && pattern[j] == '0';
        if (zero) ++j;
        int width = 0;
        while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])) && width < 100)
            width = width * 10 + (pattern[j++] - '0');
        if (j >= pattern.size() || pattern[j] != 'd' || width > 32) return "";
        std::string digits = std::to_string(f);
        if (int(digits.size()) < width) digits.insert(0, std::size_t(width) - digits.size(), zero ? '0' : ' ');
        out += digits;
        ++conversions;
        i = j;
    }
    return conversions == 1 ? out : "";
}

// --frames A:B: the scene is loaded once (keyframes and simulations are evaluated per frame from
// it), then frame A, A + 1, …, B is rendered and written (atomically, each file on its own) to the
// -o pattern; a failing frame stops the run with its error, the frames before it stay written.
int run_render_frames(const RenderArgs& args, bool stats_given) {
    auto usage = [](const std::string& m) {
        std::cerr << "imgtool: render: " << m << "\n";
        return kExitUsage;
    };
    const auto colon = args.frames.find(':');
    int a = 0, b = 0;
    try {
        std::size_t used = 0;
        if (colon == std::string::npos) throw std::invalid_argument("no colon");
        a = std::stoi(args.frames.substr(0, colon), &used);
        if (used != colon) throw std::invalid_argument("junk");
        const std::string rest = args.frames.substr(colon + 1);
        b = std::stoi(rest, &used);
        if (used != rest.size()) throw std::invalid_argument("junk");
    } catch (const std::exception&) {
        return usage("--frames expects A:B, two integer frames with A <= B (got '" + args.frames + "')");
    }
    if (a < 0 || b < a) return usage("--frames expects A:B with 0 <= A <= B (got '" + args.frames + "')");
    Shard shard;  // parse_shard (apps/cli.hpp): frame A + k is rendered when shard.selects(k)
    if (!args.shard.empty()) {
        auto parsed = parse_shard(args.shard);
        if (!parsed) return usage(parsed.error().message);
        shard = *parsed;
    }
    if (args.output.empty() || args.output == "-")
        return usage("--frames needs -o with a file name pattern, e.g. -o 'out/frame%04d.png'");
    if (frame_path(args.output, 0).empty())
        return usage("-o '" + args.output + "': with --frames the name needs exactly one %d (or %04d, ...) for the frame number");
    if (!args.vector.empty()) return usage("--vector writes one frame; use --frame N");
    auto desc = render::load_scene(args.scene);
    if (!desc) return report(desc.error());
    if (b > desc->frames - 1)
        return report(make_error(ErrorKind::invalid_argument,
                                 "--frames " + args.frames + " goes past the scene's last frame " +
                                     std::to_string(desc->frames - 1),
                                 args.scene));
    for (int f = a; f <= b; ++f) {  // the directories of every frame's file, before any work
        const std::filesystem::path dir = std::filesystem::path(frame_path(args.output, f)).parent_path();
        if (!dir.empty() && !std::filesystem::is_directory(dir))
            return report(make_error(ErrorKind::write_failed, "the folder does not exist", dir.string()));
    }
    // --shard I/N: frames A + I, A + I + N, … — a fixed subset, so N machines (GNU parallel,
    // a Slurm array) together write every frame once, each file the same whoever made it.
    Progress progress("render", (b - a - shard.index) / shard.count + 1);
    nlohmann::json frames = nlohmann::json::array();
    for (int f = a + shard.index; f <= b; f += shard.count) {
        RenderArgs one = args;
        one.frames.clear();
        one.frame = f;
        one.output = frame_path(args.output, f);
        one.json = false;
        progress.step("frame " + std::to_string(f));
        const auto t0 = std::chrono::steady_clock::now();
        if (int rc = run_render(one, false, &*desc); rc != kExitOk) return rc;
        frames.push_back({{"frame", f}, {"output", one.output},
                          {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}});
    }
    progress.done();
    if (args.json || stats_given)
        print_json({{"scene", args.scene}, {"renderer", args.renderer}, {"shard", shard.to_string()},
                    {"frames", frames}});
    return kExitOk;
}

}  // namespace

Subcommand render_command() {
    return {"render", "Render a JSON scene with the Whitted ray tracer or the rasterizer (PNG sRGB or EXR)",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<RenderArgs>();
                sub.add_option("SCENE", args->scene, "Scene file (JSON, see render/scene/SCENE.md)")->required();
                sub.add_option("--format", args->format,
                               "Output format instead of the extension (needed for '-' unless PNM)");
                sub.add_option("-o,--output", args->output,
                               "Output image: .exr/.hdr (linear float, .exr with --aov), any other "
                               "format 8-bit sRGB (.png, .jpg, .ppm, .tif, ...); '-' = stdout (optional with --vector)");
                sub.add_option("--vector", args->vector,
                               "Raster: also (or only) write the projected primitives as vector graphics, OUT.svg or OUT.eps");
                sub.add_option("--vector-style", args->vector_style,
                               "Raster --vector: fill (flat polygons in painter's order) or wire (edges, hidden ones too)")
                    ->check(CLI::IsMember({"wire", "fill"}))
                    ->capture_default_str();
                sub.add_option("--renderer", args->renderer,
                               "ray (the Whitted ray tracer, default) or raster (the OpenGL-1.x-style rasterizer)")
                    ->check(CLI::IsMember({"ray", "raster"}))
                    ->capture_default_str();
                sub.add_option("--shading", args->shading, "Raster: flat, gouraud or phong (per pixel)")
                    ->check(CLI::IsMember({"flat", "gouraud", "phong"}))
                    ->capture_default_str();
                sub.add_option("--lighting", args->lighting,
                               "Raster: course (the Phong model of the ray tracer) or gl (OpenGL's equation)")
                    ->check(CLI::IsMember({"course", "gl"}))
                    ->capture_default_str();
                sub.add_option("--msaa", args->msaa, "Raster: sub-samples per pixel (1, 2, 4, 8, 16; rotated grid)")
                    ->check(CLI::IsMember({1, 2, 4, 8, 16}))
                    ->capture_default_str();
                sub.add_option("--accum", args->accum,
                               "Raster: passes averaged in the accumulation buffer (jittered anti-aliasing; "
                               "depth of field when the camera has an aperture)")
                    ->check(CLI::Range(1, 4096))
                    ->capture_default_str();
                sub.add_option("--shutter", args->shutter,
                               "Raster with --accum: motion blur over frames A:B of a keyframed scene");
                sub.add_option("--width", args->width, "Image width (default: the scene camera's)")
                    ->check(CLI::Range(1, 16384));
                sub.add_option("--height", args->height, "Image height (default: the scene camera's)")
                    ->check(CLI::Range(1, 16384));
                sub.add_option("--spp", args->spp,
                               "Samples per pixel: jitter uses ceil(sqrt)^2; lens samples per ray for depth of field "
                               "(adaptive: not used, it takes 4 to 4^levels samples per pixel, lens points included)")
                    ->check(CLI::Range(1, 65536))
                    ->capture_default_str();
                sub.add_option("--aa", args->aa,
                               "Anti-aliasing: center, corners, subdivide (the course's corner subdivision), "
                               "adaptive (4, 16, 64 ... stratified samples, more only where their noise says so), jitter")
                    ->check(CLI::IsMember({"center", "corners", "subdivide", "adaptive", "jitter"}))
                    ->capture_default_str();
                sub.add_option("--adaptive-threshold", args->adaptive_threshold,
                               "adaptive: stop refining a pixel when the relative standard error of its mean (in a "
                               "gamma-2 scale) is at most this (default 0.08); subdivide: split where a corner colour "
                               "differs from the corners' mean by more than this (default 0.05)")
                    ->check(CLI::Range(0.0, 10.0));
                sub.add_option("--adaptive-levels", args->adaptive_levels,
                               "adaptive: at most 4^levels samples per pixel (1..6); subdivide: subdivision levels at most")
                    ->check(CLI::Range(0, 6))
                    ->capture_default_str();
                sub.add_option("--max-depth", args->max_depth, "Recursion depth (default: the scene's)")
                    ->check(CLI::Range(0, 64));
                sub.add_option("--threads", args->threads, "Worker threads (0: all cores)")
                    ->check(CLI::Range(0, 1024))
                    ->capture_default_str();
                sub.add_option("--accel", args->accel, "Acceleration: auto, none, bvh, octree")
                    ->check(CLI::IsMember({"auto", "none", "bvh", "octree"}))
                    ->capture_default_str();
                sub.add_option("--aov", args->aov, "Extra EXR channels: depth, normal, albedo")->delimiter(',');
                auto* stats = sub.add_option("--stats", args->stats_file,
                                             "Print render statistics as JSON (or write them to FILE)")
                                  ->expected(0, 1);
                sub.add_option("--frame", args->frame, "Frame of an animated scene")->capture_default_str();
                sub.add_option("--frames", args->frames,
                               "Render frames A..B (A:B, inclusive) of an animated scene; -o is a pattern "
                               "with one %d or %04d, e.g. 'out/frame%04d.png'");
                sub.add_option("--shard", args->shard,
                               "With --frames: render only shard I of N (I/N, 0 <= I < N): frames A+I, A+I+N, ... "
                               "(for GNU parallel or a Slurm job array; see scripts/render_shards_*)");
                sub.add_option("--seed", args->seed, "Seed of the per-pixel random numbers")->capture_default_str();
                sub.add_flag("--no-packets", args->no_packets,
                             "Trace every primary ray alone instead of in 8x8 packets (for comparison)");
                sub.add_flag("--shadow-packets", args->shadow_packets,
                             "Ray tracer: trace the shadow rays of each primary packet towards a point or spot "
                             "light as one packet from the light (off by default: on the shipped scenes it "
                             "visits fewer nodes but takes 2-13 % more time)");
                sub.add_flag("--shadow-cache", args->shadow_cache,
                             "Ray tracer: test each light's last occluder first on its next shadow ray (the "
                             "same image; off by default: on the shipped scenes it saves 2-7 % of the node "
                             "visits but the time goes from 3 % less to 4 % more)");
                sub.add_flag("--flatten", args->flatten,
                             "Ray tracer: copy instanced meshes into world space instead of tracing them in their "
                             "own space through one shared BVH per mesh (for comparison; more memory)");
                sub.add_flag("--json", args->json, "Print a JSON summary (statistics) on stdout");
                set_examples(sub, {"imgtool render data/scenes/whitted.json -o whitted.png",
                                   "imgtool render data/scenes/bunny.json -o bunny.exr --aov depth,normal,albedo",
                                   "imgtool render data/scenes/whitted.json -o w.png --aa adaptive --stats",
                                   "imgtool render data/scenes/dof.json -o dof.png --spp 64",
                                   "imgtool render data/scenes/animation.json -o f10.png --frame 10",
                                   "imgtool render data/scenes/animation.json --frames 0:23 -o 'out/frame%04d.png'",
                                   "imgtool render data/scenes/whitted.json --renderer raster --shading phong --msaa 4 -o w.png",
                                   "imgtool render data/scenes/polygons.json --renderer raster --vector p.svg -o p.png"});
                return [args, stats] {
                    const bool given = stats->count() > 0;
                    if (!args->frames.empty()) return run_render_frames(*args, given);
                    if (!args->shard.empty()) {
                        std::cerr << "imgtool: render: --shard selects frames of --frames A:B\n";
                        return kExitUsage;
                    }
                    return args->vector.empty() && !args->output.empty() ? run_render(*args, given)
                                                                          : run_render_vector(*args, given);
                };
            }};
}

}  // namespace imgtool::cli
