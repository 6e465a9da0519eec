#include "apps/demo_extras.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/gamut_job.hpp"
#include "apps/image_formats.hpp"
#include "codec/jpeg/jpeg_decoder.hpp"
#include "codec/jpeg/jpeg_encoder.hpp"
#include "color/delta_e.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"
#include "quantize/paletted_png.hpp"
#include "quantize/quantizer.hpp"
#include "render/scene/scene_json.hpp"
#include "render/raster/scene_renderer.hpp"
#include "render/ray/tracer.hpp"

namespace imgtool::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string fixed(double v, int digits) {
    if (std::isinf(v)) return "inf";
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}

// One row: the decoded result against the (8-bit RGB) original.
Result<nlohmann::json> measure(const std::string& image, const std::string& step,
                               const std::string& output, ConstImageView original,
                               ConstImageView decoded, double ms) {
    auto st = error_stats(original, decoded);
    if (!st) return st.error();
    auto de = color::delta_e2000_stats(original, decoded);
    if (!de) return de.error();
    std::error_code ec;
    const auto bytes = fs::file_size(output, ec);
    const double bpp = 8.0 * double(bytes) / (double(original.width()) * original.height());
    nlohmann::json row{{"image", image},           {"step", step},
                       {"output", output},         {"file_bytes", bytes},
                       {"bits_per_pixel", bpp},    {"de2000_mean", de->mean},
                       {"de2000_max", de->max},    {"milliseconds", ms}};
    row["psnr_db"] = std::isinf(st->psnr_db) ? nlohmann::json("inf") : nlohmann::json(st->psnr_db);
    return row;
}

}  // namespace

Result<nlohmann::json> run_demo_extras(const std::vector<std::string>& images,
                                       const std::string& data_dir, const std::string& out_dir,
                                       bool print_table) {
    const fs::path out = fs::path(out_dir) / "extras";
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) return make_error(ErrorKind::write_failed, ec.message(), out.string());

    nlohmann::json rows = nlohmann::json::array();
    if (print_table)
        std::cout << "\n" << std::left << std::setw(14) << "image" << std::setw(15) << "step"
                  << std::right << std::setw(10) << "bytes" << std::setw(8) << "bpp"
                  << std::setw(10) << "PSNR dB" << " ΔE00 mean" << std::setw(9)
                  << "ms" << "\n";
    for (const std::string& file : images) {
        auto img = load_image(file);
        if (!img) return img.error();
        auto rgb = convert(img->view(), SampleType::uint8, 3);  // both steps work on 8-bit RGB
        if (!rgb) return rgb.error();
        const std::string stem = fs::path(file).stem().string();

        // imgtool's own baseline JPEG, quality 75, 4:2:0, optimized tables; decoded again.
        auto t0 = Clock::now();
        codec::JpegEncodeOptions jo;
        jo.optimize = true;
        auto bytes = codec::encode_jpeg(rgb->view(), jo);
        if (!bytes) return bytes.error();
        const std::string jpg = (out / (stem + ".jpeg-q75.jpg")).string();
        if (Status s = write_file_atomic(jpg, *bytes); !s) return s.error();
        auto decoded = codec::decode_jpeg(*bytes);
        if (!decoded) return decoded.error();
        auto jrow = measure(file, "own-jpeg-q75", jpg, rgb->view(), decoded->view(), ms_since(t0));
        if (!jrow) return jrow.error();
        rows.push_back(*jrow);

        // 256 colours by k-means, no dithering, written as a paletted PNG.
        t0 = Clock::now();
        quantize::QuantizeOptions qo;
        auto indexed = quantize::quantize_image(rgb->view(), qo);
        if (!indexed) return indexed.error();
        const std::string png = (out / (stem + ".kmeans-256.png")).string();
        if (Status s = quantize::write_paletted_png(png, *indexed); !s) return s.error();
        auto expanded = quantize::expand(*indexed);
        if (!expanded) return expanded.error();
        auto qrow = measure(file, "kmeans-256", png, rgb->view(), expanded->view(), ms_since(t0));
        if (!qrow) return qrow.error();
        rows.push_back(*qrow);

        if (print_table)
            for (const auto* r : {&*jrow, &*qrow})
                std::cout << std::left << std::setw(14) << stem << std::setw(15)
                          << (*r)["step"].get<std::string>() << std::right << std::setw(10)
                          << (*r)["file_bytes"].get<std::uint64_t>() << std::setw(8)
                          << fixed((*r)["bits_per_pixel"].get<double>(), 2) << std::setw(10)
                          << ((*r)["psnr_db"].is_string() ? std::string("inf")
                                                     : fixed((*r)["psnr_db"].get<double>(), 2))
                          << std::setw(10)
                          << fixed((*r)["de2000_mean"].get<double>(), 3) << std::setw(9)
                          << fixed((*r)["milliseconds"].get<double>(), 1) << "\n";
    }

    nlohmann::json result{{"images", rows}};
    // The gamut diagram plots chromaticities: of the first colour image (a grey one has none).
    std::string colour_image;
    for (const std::string& file : images) {
        auto info = probe_image(file);
        if (info && info->channels >= 3) {
            colour_image = file;
            break;
        }
    }
    if (!colour_image.empty()) {
        GamutJob job;
        job.spaces = {"srgb", "p3", "rec2020", "printer"};
        job.image = colour_image;
        job.output = (out / "gamut.png").string();
        job.size = 700;
        auto g = gamut_job(job);
        if (!g) return g.error();
        result["gamut"] = *g;
        if (print_table) {
            std::cout << "\ngamut diagram " << job.output << " (" << job.image << "): outside";
            for (const auto& s : (*g)["spaces"])
                std::cout << " " << s["name"].get<std::string>() << " "
                          << fixed(s["outside_percent"].get<double>(), 3) << " %";
            std::cout << "\n";
        }
    }

    const fs::path scene = fs::path(data_dir) / "scenes" / "whitted.json";
    if (fs::exists(scene)) {
        auto t0 = Clock::now();
        auto desc = render::load_scene(scene.string());
        if (!desc) return desc.error();
        auto sc = render::scene_at_frame(*desc, 0);
        if (!sc) return sc.error();
        render::RenderOptions ro;
        ro.width = 320;
        ro.height = 240;
        auto r = render::render(*sc, ro);
        if (!r) return r.error();
        auto rgb = render::to_srgb8(*r);
        if (!rgb) return rgb.error();
        const std::string png = (out / "whitted.png").string();
        if (Status s = save_image(png, rgb->view(), {}); !s) return s.error();
        const double ms = ms_since(t0);
        result["render"] = {{"scene", scene.string()}, {"output", png}, {"width", 320},
                            {"height", 240}, {"milliseconds", ms}};
        if (print_table)
            std::cout << "ray traced " << scene.string() << " at 320x240 -> " << png << " ("
                      << fixed(ms, 1) << " ms)\n";

        // The same frame through the rasterizer (per-pixel Phong, 4x MSAA), compared with the
        // ray-traced one: they differ where the ray tracer has shadows and mirrors.
        t0 = Clock::now();
        render::raster::SceneRasterOptions rso;
        rso.width = 320;
        rso.height = 240;
        rso.shading = render::raster::Shading::phong;
        rso.msaa = 4;
        auto rr = render::raster::render_scene_raster(*sc, rso);
        if (!rr) return rr.error();
        render::RenderResult film;
        film.width = rr->width;
        film.height = rr->height;
        film.rgb = rr->rgb;
        auto rrgb = render::to_srgb8(film);
        if (!rrgb) return rrgb.error();
        const std::string rpng = (out / "whitted_raster.png").string();
        if (Status s = save_image(rpng, rrgb->view(), {}); !s) return s.error();
        const double rms = ms_since(t0);
        auto diff = error_stats(rgb->view(), rrgb->view());
        if (!diff) return diff.error();
        result["raster"] = {{"scene", scene.string()}, {"output", rpng}, {"width", 320}, {"height", 240},
                            {"milliseconds", rms}, {"triangles", rr->stats.triangles_in},
                            {"psnr_vs_ray_db", diff->psnr_db}};
        if (print_table)
            std::cout << "rasterized " << scene.string() << " at 320x240 (Phong, 4x MSAA) -> " << rpng << " ("
                      << fixed(rms, 1) << " ms, " << rr->stats.triangles_in << " triangles, "
                      << fixed(diff->psnr_db, 1) << " dB against the ray-traced frame: no shadows or mirrors)\n";
    }
    return result;
}

}  // namespace imgtool::cli
