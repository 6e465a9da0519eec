// imgtool quantize IN OUT --colors N [--method ...] [--dither ...] [--space ...]: colour
// quantization to a palette (paletted PNG when OUT is .png, else the quantized image as a normal
// file), or --bits 565 etc. for uniform depth reduction; PSNR, mean ΔE00 and time reported.
// `quantize IN... --out-dir DIR [--ext E] [--shard I/N]` quantizes several inputs (the batch
// form, apps/cli.hpp; default extension png).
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
    BatchArgs batch;  // IN OUT, or IN... --out-dir DIR
};

nlohmann::json number(double v) {
    if (std::isfinite(v)) return v;
    if (std::isnan(v)) return nullptr;
    return v > 0 ? "inf" : "-inf";
}

// One input to one output: the JSON summary (the text line is made from it).
Result<nlohmann::json> quantize_one(const QuantizeArgs& args, bool depth_mode) {
    namespace q = quantize;
    auto img = load_image(args.input);
    if (!img) return img.error();
    auto rgb = q::to_rgb8(img->view());
    if (!rgb) return Error{rgb.error().kind, rgb.error().message, args.input, {}};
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
        if (!r) return Error{r.error().kind, r.error().message, args.input, {}};
        out = std::move(*r);
    } else {
        auto r = q::quantize_image(rgb->view(), opts, &info);
        if (!r) return Error{r.error().kind, r.error().message, args.input, {}};
        indexed = std::move(*r);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (indexed) {
        auto e = q::expand(*indexed);
        if (!e) return e.error();
        out = std::move(*e);
    }
    out.set_color_space(ColorSpace::srgb);

    // Outputs: the swatch first, so a failure there leaves no half-done pair.
    if (!args.palette_out.empty()) {
        auto swatch = q::palette_swatch(indexed->palette);
        if (!swatch) return swatch.error();
        if (Status st = save_image(args.palette_out, swatch->view(), {}); !st) return st.error();
    }
    // A palette image is written as a paletted PNG when the output is PNG (the registry decides).
    auto out_format = output_format(args.output, {});
    const bool paletted = indexed && !args.truecolor && out_format && *out_format == "png";
    if (indexed && !args.truecolor) {
        if (Status st = save_indexed_image(args.output, *indexed, {}); !st) return st.error();
    } else if (Status st = save_image(args.output, out.view(), {}); !st) {
        return st.error();
    }

    auto err = error_stats(rgb->view(), out.view());
    if (!err) return err.error();
    auto de = color::delta_e2000_stats(rgb->view(), out.view());
    if (!de) return de.error();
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
    return j;
}

// The one-line text form (nothing when the image went to stdout).
void print_quantize_line(const nlohmann::json& j) {
    const std::string output = j["output"];
    if (output == "-") return;
    std::ostringstream s;
    s << output << ": ";
    if (j["mode"] == "depth") {
        s << "depth " << j["bits"].get<std::string>();
    } else {
        const std::size_t size = j["palette_size"];
        s << size << " colours (" << j["method"].get<std::string>() << ", " << j["space"].get<std::string>()
          << (j["paletted_png"].get<bool>() ? ", paletted PNG " + std::to_string(j["png_bit_depth"].get<int>()) + "-bit"
                                            : "")
          << ")";
    }
    s << ", dither " << j["dither"].get<std::string>() << ", PSNR ";
    if (j["psnr_db"].is_string()) {
        s << "inf";  // identical images
    } else if (j["psnr_db"].is_null()) {
        s << "nan";
    } else {
        s << std::fixed << std::setprecision(2) << j["psnr_db"].get<double>();
    }
    s << " dB, mean ΔE00 " << std::fixed << std::setprecision(2) << j["delta_e00_mean"].get<double>() << ", "
      << std::setprecision(1) << j["seconds"].get<double>() * 1e3 << " ms\n";
    std::cout << s.str();
}

int run_quantize(const QuantizeArgs& args, bool depth_mode) {
    BatchPlan plan;
    if (int rc = plan_batch("quantize", args.batch, "png", plan); rc != kExitOk) return rc;
    if (plan.batch && !args.palette_out.empty()) {  // before run_batch creates the folder
        std::cerr << "imgtool: quantize: --palette-out names one file; it does not go with --out-dir\n"
                     "Run with --help for more information.\n";
        return kExitUsage;
    }
    return run_batch(
        "quantize", plan, args.json,
        [&](const BatchJob& job) {
            QuantizeArgs one = args;
            one.input = job.input;
            one.output = job.output;
            return quantize_one(one, depth_mode);
        },
        print_quantize_line);
}

}  // namespace

Subcommand quantize_command() {
    return {"quantize", "Reduce colours to a palette (paletted PNG) or reduce the bit depth",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<QuantizeArgs>();
                add_batch_options(sub, args->batch,
                                  "IN OUT: the input image (" + read_formats_help() +
                                      ") and the output: .png gives a paletted PNG, other formats the "
                                      "quantized image ('-' for PNM on stdout); with --out-dir: the "
                                      "inputs IN...",
                                  "the outputs' extension, which chooses their format like OUT's "
                                  "would (default png: paletted PNG)");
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
                             "Print one JSON object (palette size, PSNR, ΔE00, time); with "
                             "--out-dir an array, one object per input");
                set_examples(sub, {"imgtool quantize kodim01.png k1.png --colors 64",
                                   "imgtool quantize kodim01.png k1.png --colors 16 --dither fs "
                                   "--palette-out k1-palette.png",
                                   "imgtool quantize kodim01.png k1.png --method octree --space lab --json",
                                   "imgtool quantize kodim01.png k1-565.png --bits 565 --dither bayer4",
                                   "imgtool quantize data/images --out-dir out/q64 --colors 64 --dither fs",
                                   "imgtool quantize a.png b.png c.png d.png --out-dir out/q --shard 0/2 --json"});
                return [args, bits] { return run_quantize(*args, bits->count() > 0); };
            }};
}

}  // namespace imgtool::cli
