// Render: render(scene, renderer='ray'|'raster', ...) -> (float32 image, stats dict), the work of
// `imgtool render` (apps/cmd_render.cpp run_render) without the file output: the scene loaded
// (a file, or a dict parsed by the same parser, render/scene/scene_json.hpp, so its errors name
// the same JSON paths), one frame flattened, then the Whitted ray tracer (render/ray/tracer.hpp)
// or the rasterizer (render/raster/scene_renderer.hpp). output='srgb8' gives the bytes the CLI
// writes to a PNG (render::to_srgb8); the default is the linear float32 film of its EXR output.
#include <chrono>
#include <filesystem>

#include "apps/python/bindings.hpp"
#include "apps/render_output.hpp"
#include "render/ray/sampling.hpp"
#include "render/scene/scene_json.hpp"

namespace imgtool::python {

namespace {

struct RenderArgs {
    std::string renderer = "ray";
    int width = 0, height = 0, spp = 1, max_depth = -1, threads = 0;
    std::string aa = "center", accel = "auto";
    double frame = 0, adaptive_threshold = -1;  // -1: the mode's default
    int adaptive_levels = 3;
    std::uint64_t seed = 0;
    bool packets = true, flatten = false;
    std::string shading = "gouraud", lighting = "course";
    int msaa = 1, accum = 1;
    std::string output = "linear";
};

// The scene: a path (str or os.PathLike) or a dict in the format of render/scene/SCENE.md;
// relative file names of a dict resolve against base_dir (default: the working directory).
Result<render::SceneDesc> load(const py::object& scene, const std::string& base_dir, std::string& name) {
    if (py::isinstance<py::dict>(scene)) {
        const std::string text = py::module_::import("json").attr("dumps")(scene).cast<std::string>();
        name = "<dict>";
        const std::string dir = base_dir.empty() ? std::filesystem::current_path().string() : base_dir;
        py::gil_scoped_release nogil;
        return render::parse_scene(text, name, dir);
    }
    name = py::str(py::module_::import("os").attr("fspath")(scene)).cast<std::string>();
    py::gil_scoped_release nogil;
    return render::load_scene(name);
}

Image film_image(int width, int height, std::vector<float> rgb, bool srgb8) {
    render::RenderResult film;
    film.width = width;
    film.height = height;
    film.rgb = std::move(rgb);
    return unwrap(srgb8 ? render::to_srgb8(film) : render::to_linear_float(film));
}

py::tuple render_scene(const py::object& scene, const RenderArgs& a, const std::string& base_dir) {
    if (a.renderer != "ray" && a.renderer != "raster") invalid_argument("renderer must be 'ray' or 'raster'");
    if (!render::parse_aa_mode(a.aa)) {
        std::string names;  // the modes of render/ray/sampling.hpp, in their order
        for (int m = 0; m <= int(render::AaMode::jitter); ++m)
            names += (m ? ", " : "") + std::string(render::to_string(render::AaMode(m)));
        invalid_argument("aa must be one of " + names + " (got '" + a.aa + "')");
    }
    if (a.accel != "auto" && a.accel != "none" && a.accel != "bvh" && a.accel != "octree")
        invalid_argument("accel must be auto, none, bvh or octree");
    if (a.shading != "flat" && a.shading != "gouraud" && a.shading != "phong")
        invalid_argument("shading must be flat, gouraud or phong");
    if (a.lighting != "course" && a.lighting != "gl") invalid_argument("lighting must be course or gl");
    if (a.msaa != 1 && a.msaa != 2 && a.msaa != 4 && a.msaa != 8 && a.msaa != 16)
        invalid_argument("msaa must be 1, 2, 4, 8 or 16");
    if (a.output != "linear" && a.output != "srgb8") invalid_argument("output must be 'linear' or 'srgb8'");
    if (a.width < 0 || a.height < 0 || a.spp < 1 || a.accum < 1)
        invalid_argument("width and height must be >= 0 (0: the camera's), spp and accum >= 1");
    std::string name;
    const auto t0 = std::chrono::steady_clock::now();
    render::SceneDesc desc = unwrap(load(scene, base_dir, name), name);
    if (a.frame < 0 || a.frame > desc.frames - 1)
        throw ImgtoolError(make_error(ErrorKind::invalid_argument,
                                      "frame " + std::to_string(a.frame) + " is outside 0.." +
                                          std::to_string(desc.frames - 1),
                                      name));
    const bool srgb8 = a.output == "srgb8";
    py::gil_scoped_release nogil;
    // As `imgtool render`: the ray tracer keeps instanced meshes in their own space (two-level
    // BVH) unless flatten; the rasterizer draws world-space triangles.
    render::FlattenOptions flat;
    flat.instance_meshes = a.renderer != "raster" && !a.flatten;
    render::Scene sc = unwrap(render::scene_at_frame(desc, a.frame, flat), name);
    const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (a.renderer == "raster") {
        namespace rr = render::raster;
        rr::SceneRasterOptions ro;
        ro.width = a.width;
        ro.height = a.height;
        ro.threads = a.threads;
        ro.msaa = a.msaa;
        ro.shading = a.shading == "flat"    ? rr::Shading::flat
                     : a.shading == "phong" ? rr::Shading::phong
                                            : rr::Shading::gouraud;
        ro.lighting = a.lighting == "gl" ? rr::SpecularModel::gl : rr::SpecularModel::course;
        rr::AccumOptions acc;
        acc.passes = a.accum;
        auto r = unwrap(a.accum > 1 ? rr::render_scene_raster_accum(desc, a.frame, ro, acc)
                                    : rr::render_scene_raster(sc, ro),
                        name);
        nlohmann::json stats = cli::raster_stats_json(r);
        stats["times_s"]["load"] = load_s;
        stats["shading"] = a.shading;
        stats["lighting"] = a.lighting;
        stats["msaa"] = a.msaa;
        stats["accum_passes"] = r.passes;
        stats["frame"] = a.frame;
        Image img = film_image(r.width, r.height, std::move(r.rgb), srgb8);
        py::gil_scoped_acquire gil;
        return py::make_tuple(to_array(std::move(img)), to_python(stats));
    }
    render::RenderOptions o;
    o.width = a.width;
    o.height = a.height;
    o.spp = a.spp;
    o.aa = *render::parse_aa_mode(a.aa);
    o.max_depth = a.max_depth;
    o.threads = a.threads;
    o.frame = int(a.frame);
    o.seed = a.seed;
    o.packets = a.packets;
    o.adaptive_threshold = a.adaptive_threshold;
    o.adaptive_levels = a.adaptive_levels;
    o.accel = a.accel == "none"     ? render::AccelChoice::none
              : a.accel == "bvh"    ? render::AccelChoice::bvh
              : a.accel == "octree" ? render::AccelChoice::octree
                                    : render::AccelChoice::automatic;
    render::RenderResult result = unwrap(render::render(sc, o), name);
    result.times.load_s = load_s;
    Image img = unwrap(srgb8 ? render::to_srgb8(result) : render::to_linear_float(result));
    nlohmann::json stats = cli::render_stats_json(result);
    stats["aa"] = a.aa;
    stats["spp"] = a.spp;
    stats["frame"] = a.frame;
    py::gil_scoped_acquire gil;
    return py::make_tuple(to_array(std::move(img)), to_python(stats));
}

}  // namespace

void register_render(py::module_& m) {
    m.def(
        "render",
        [](const py::object& scene, const std::string& renderer, int width, int height,
           const std::string& aa, int spp, double frame, int max_depth, int threads,
           const std::string& accel, std::uint64_t seed, bool packets, bool flatten,
           double adaptive_threshold,
           int adaptive_levels, const std::string& shading, const std::string& lighting, int msaa,
           int accum, const std::string& output, const std::string& base_dir) {
            RenderArgs a;
            a.renderer = renderer;
            a.width = width;
            a.height = height;
            a.aa = aa;
            a.spp = spp;
            a.frame = frame;
            a.max_depth = max_depth;
            a.threads = threads;
            a.accel = accel;
            a.seed = seed;
            a.packets = packets;
            a.flatten = flatten;
            a.adaptive_threshold = adaptive_threshold;
            a.adaptive_levels = adaptive_levels;
            a.shading = shading;
            a.lighting = lighting;
            a.msaa = msaa;
            a.accum = accum;
            a.output = output;
            return render_scene(scene, a, base_dir);
        },
        "scene"_a, py::kw_only(), "renderer"_a = "ray", "width"_a = 0, "height"_a = 0,
        "aa"_a = "center", "spp"_a = 1, "frame"_a = 0.0, "max_depth"_a = -1, "threads"_a = 0,
        "accel"_a = "auto", "seed"_a = std::uint64_t(0), "packets"_a = true,
        "flatten"_a = false, "adaptive_threshold"_a = -1.0, "adaptive_levels"_a = 3, "shading"_a = "gouraud",
        "lighting"_a = "course", "msaa"_a = 1, "accum"_a = 1, "output"_a = "linear",
        "base_dir"_a = "",
        R"doc(Render a scene (a JSON file path, or the same structure as a dict) as
`imgtool render` does; returns (image, stats).

renderer 'ray' (Whitted ray tracer: aa 'center'|'corners'|'subdivide'|'adaptive'|'jitter',
spp, max_depth, accel, seed, adaptive_threshold (-1: the mode's default), flatten (world-space
copies of instanced meshes instead of the two-level BVH)) or 'raster' (shading 'flat'|'gouraud'|'phong', lighting 'course'|'gl', msaa,
accum passes); width/height 0 take the camera's; frame of an animation; threads 0 = all cores.
image: H×W×3 float32 linear sRGB (output='srgb8': the uint8 bytes of the CLI's PNG). stats:
the dict of `imgtool render --stats` (rays, timings, ...). Errors in a dict scene name its JSON
path ("scene.objects[0].radius: ...") like errors in a file.

    >>> img, stats = imgtool.render('data/scenes/whitted.json', width=320, height=240,
    ...                             aa='adaptive')
    >>> stats['rays']['total'])doc");
}

}  // namespace imgtool::python
