// imgtool quantize IN OUT --colors N [--method ...] [--dither ...] [--space ...]: colour
// quantization to a palette (paletted PNG when OUT is .png, else the quantized image as a normal
// file), or --bits 565 etc. for uniform depth reduction; PSNR, mean ΔE00 and time reported.
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/cli.hpp"
#include "apps/image_formats.hpp"
#include "color/delta_e.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"
#include "quantize/depth.hpp"
#include "quantize/paletted_png.hpp"
#include "quantize/quantizer.hpp"
#include "quantize/swatch.hpp"

namespace imgtool::cli {

namespace {

struct QuantizeArgs {
    std::string input, output, palette_out, bits;
    int colors = 256;
    std::string method = "kmeans", dither = "none", space = "rgb";
    int threads = 0;
    bool truecolor = false, json = false;
};

nlohmann::json number(double v) {
    if (std::isfinite(v)) return v;
    if (std::isnan(v)) return nullptr;
    return v > 0 ? "inf" : "-inf";
}

int run_quantize(const QuantizeArgs& args, bool depth_mode) {
    namespace q = quantize;
    auto img = load_image(args.input);
    if (!img) return report(img.error());
    auto rgb = q::to_rgb8(img->view());
    if (!rgb) return report(Error{rgb.error().kind, rgb.error().message, args.input, {}});
    rgb->set_color_space(ColorSpace::srgb);

    q::QuantizeOptions opts;
    opts.colors = args.colors;
    opts.method = q::parse_method(args.method).value();  // CLI11 checked the names
    opts.dither = q::parse_dither(args.dither).value();
    opts.space = q::parse_space(args.space).value();
    opts.threads = args.threads;

    const auto t0 = std::chrono::steady_clock::now();
    Image out;
    std::optional<q::IndexedImage> indexed;
    q::QuantizeInfo info;
    if (depth_mode) {
        auto r = q::reduce_depth(rgb->view(), q::parse_depth(args.bits).value(), opts.dither,
                                 opts.threads);
        if (!r) return report(Error{r.error().kind, r.error().message, args.input, {}});
        out = std::move(*r);
    } else {
        auto r = q::quantize_image(rgb->view(), opts, &info);
        if (!r) return report(Error{r.error().kind, r.error().message, args.input, {}});
        indexed = std::move(*r);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (indexed) {
        auto e = q::expand(*indexed);
        if (!e) return report(e.error());
        out = std::move(*e);
    }
    out.set_color_space(ColorSpace::srgb);

    // Outputs: the swatch first, so a failure there leaves no half-done pair.
    if (!args.palette_out.empty()) {
        auto swatch = q::palette_swatch(indexed->palette);
        if (!swatch) return report(swatch.error());
        if (Status st = save_image(args.palette_out, swatch->view(), {}); !st)
            return report(st.error());
    }
    // A palette image is written as a paletted PNG when the output is PNG (the registry decides).
    auto out_format = output_format(args.output, {});
    const bool paletted = indexed && !args.truecolor && out_format && *out_format == "png";
    if (indexed && !args.truecolor) {
        if (Status st = save_indexed_image(args.output, *indexed, {}); !st)
            return report(st.error());
    } else if (Status st = save_image(args.output, out.view(), {}); !st) {
        return report(st.error());
    }

    auto err = error_stats(rgb->view(), out.view());
    if (!err) return report(err.error());
    auto de = color::delta_e2000_stats(rgb->view(), out.view());
    if (!de) return report(de.error());
    if (args.json) {
        nlohmann::json j{{"input", args.input},
                         {"output", args.output},
                         {"width", rgb->width()},
                         {"height", rgb->height()},
                         {"channels", rgb->channels()},
                         {"dither", args.dither},
                         {"psnr_db", number(err->psnr_db)},
                         {"mse", err->mse},
                         {"delta_e00_mean", de->mean},
                         {"delta_e00_p95", de->p95},
                         {"delta_e00_max", de->max},
                         {"seconds", seconds}};
        if (depth_mode) {
            j["mode"] = "depth";
            j["bits"] = q::depth_name(q::parse_depth(args.bits).value());
        } else {
            j["mode"] = "palette";
            j["method"] = args.method;
            j["space"] = args.space;
            j["colors_requested"] = args.colors;
            j["palette_size"] = indexed->palette.size();
            j["distinct_colors"] = info.distinct_colors;
            j["exact"] = info.exact;
            if (opts.method == q::Method::kmeans) j["kmeans_iterations"] = info.kmeans_iterations;
            j["paletted_png"] = paletted;
            if (paletted) j["png_bit_depth"] = q::png_bit_depth(indexed->palette.size());
        }
        if (!args.palette_out.empty()) j["palette_out"] = args.palette_out;
        print_json(j);
    } else if (args.output != "-") {
        std::ostringstream s;
        s << args.output << ": ";
        if (depth_mode) {
            s << "depth " << q::depth_name(q::parse_depth(args.bits).value());
        } else {
            s << indexed->palette.size() << " colours (" << args.method << ", " << args.space
              << (paletted ? ", paletted PNG " + std::to_string(q::png_bit_depth(indexed->palette.size())) + "-bit" : "")
              << ")";
        }
        s << ", dither " << args.dither << ", PSNR ";
        if (std::isinf(err->psnr_db)) {
            s << "inf";
        } else {
            s << std::fixed << std::setprecision(2) << err->psnr_db;
        }
        s << " dB, mean ΔE00 " << std::fixed << std::setprecision(2) << de->mean << ", "
          << std::setprecision(1) << seconds * 1e3 << " ms\n";
        std::cout << s.str();
    }
    return kExitOk;
}

}  // namespace

Subcommand quantize_command() {
    return {"quantize", "Reduce colours to a palette (paletted PNG) or reduce the bit depth",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<QuantizeArgs>();
                sub.add_option("IN", args->input, "Input image: " + read_formats_help())
                    ->required();
                sub.add_option("OUT", args->output,
                               "Output: .png gives a paletted PNG, other formats the quantized "
                               "image ('-' for PNM on stdout)")
                    ->required();
                auto* colors = sub.add_option("--colors", args->colors, "Palette size, 1-256")
                                   ->check(CLI::Range(1, 256))
                                   ->capture_default_str();
                auto* bits = sub.add_option("--bits", args->bits,
                                            "Depth reduction instead of a palette: 565, 555, 444, "
                                            "332, 4444, 5551 or one digit n (n bits per channel)")
                                 ->check([](const std::string& s) -> std::string {
                                     auto f = quantize::parse_depth(s);
                                     return f ? "" : f.error().message;
                                 });
                bits->excludes(colors);
                auto* method = sub.add_option("--method", args->method, "Palette method")
                                   ->check(CLI::IsMember({"kmeans", "median-cut", "octree", "popularity"}))
                                   ->capture_default_str();
                sub.add_option("--dither", args->dither, "Dithering")
                    ->check(CLI::IsMember({"none", "fs", "bayer4", "bayer8"}))
                    ->capture_default_str();
                auto* space = sub.add_option("--space", args->space,
                                             "Colour distance: rgb (sRGB values), weighted "
                                             "(2/4/3 RGB weights), linear (linear RGB), lab (CIE L*a*b*)")
                                  ->check(CLI::IsMember({"rgb", "weighted", "linear", "lab"}))
                                  ->capture_default_str();
                auto* palette = sub.add_option("--palette-out", args->palette_out,
                                               "Also write the palette as a swatch image");
                auto* truecolor = sub.add_flag("--truecolor", args->truecolor,
                                               "Write a .png as normal RGB(A), not paletted");
                bits->excludes(method)->excludes(space)->excludes(palette)->excludes(truecolor);
                sub.add_option("--threads", args->threads,
                               "Threads (0 = all cores); the output is the same for any count")
                    ->check(CLI::Range(0, 256))
                    ->capture_default_str();
                sub.add_flag("--json", args->json,
                             "Print one JSON object (palette size, PSNR, ΔE00, time)");
                set_examples(sub, {"imgtool quantize kodim01.png k1.png --colors 64",
                                   "imgtool quantize kodim01.png k1.png --colors 16 --dither fs "
                                   "--palette-out k1-palette.png",
                                   "imgtool quantize kodim01.png k1.png --method octree --space lab --json",
                                   "imgtool quantize kodim01.png k1-565.png --bits 565 --dither bayer4"});
                return [args, bits] { return run_quantize(*args, bits->count() > 0); };
            }};
}

}  // namespace imgtool::cli
