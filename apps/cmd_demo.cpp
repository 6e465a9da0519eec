// imgtool demo: the main job's pipeline on shipped data. Reads each image in
// DATA/images, convert it through several formats, sample types and layouts, read it back,
// compare with the original and print a table; code each image losslessly into the .itc
// container; code DATA/sequence by temporal differences in its three modes; then the extras of
// demo_extras.hpp (own JPEG, quantization, gamut diagram, ray-traced scene).
//
// `imgtool demo NAME` runs one of the rasterizer's annotated demos instead (issue 14,
// apps/raster_demos/raster_demos.hpp), `imgtool demo all` every one, `imgtool demo --list` names
// them. A named demo writes into OUT/NAME (OUT is --out, default out/demo, the same root as the
// main pipeline's outputs) and prints every file it wrote.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string_view>

#include "apps/bench/inputs.hpp"
#include "apps/cli.hpp"
#include "apps/image_formats.hpp"
#include "apps/demo_extras.hpp"
#include "apps/raster_demos/raster_demos.hpp"
#include "apps/seq_report.hpp"
#include "codec/lossless/container.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_convert.hpp"
#include "color/core/image_io.hpp"
#include "color/core/metrics.hpp"

namespace imgtool::cli {

namespace {

namespace fs = std::filesystem;

struct DemoArgs {
    std::string data = "data";
    std::string out = "out/demo";
    bool json = false;
    std::string name;   // a rasterizer demo, "all", or empty: the main pipeline
    bool list = false;  // --list
};

// One conversion of the demo: write the original as `ext` with this type/layout, read it back.
struct Step {
    const char* name;
    const char* ext;
    SampleType type;
    int channels;  // 0 = keep
    int quality;
};

constexpr Step kSteps[] = {
    {"png-8", "png", SampleType::uint8, 0, 95},
    {"png-16", "png", SampleType::uint16, 0, 95},
    {"exr-float", "exr", SampleType::float32, 0, 95},
    {"tiff-16", "tif", SampleType::uint16, 0, 95},
    {"ppm-8", "ppm", SampleType::uint8, 0, 95},
    {"jpeg-q90", "jpg", SampleType::uint8, 0, 90},
    {"jpeg-q50", "jpg", SampleType::uint8, 0, 50},
    {"gray-pgm", "pgm", SampleType::uint8, 1, 95},
    {"itc-lossless", "itc", SampleType::uint8, 0, 0},
};

// The image file round trip of a step: write through OpenImageIO, read back.
Result<Image> write_and_read(const std::string& path, ConstImageView image, int quality) {
    WriteOptions wopt;
    wopt.quality = quality;
    if (Status st = write_image(path, image, wopt); !st) return st.error();
    return load_image(path);
}

// The codec round trip: the `lossless` preset into an .itc container, decoded again.
Result<Image> write_and_read_itc(const std::string& path, ConstImageView image) {
    auto enc = codec::encode_lossless(image);
    if (!enc) return enc.error();
    const codec::ImageShape shape{image.width(), image.height(), image.channels(), image.type()};
    if (Status st = write_file_atomic(path, codec::write_container(shape, image.color_space(), *enc));
        !st)
        return st.error();
    auto bytes = read_file_bytes(path);
    if (!bytes) return bytes.error();
    return codec::decode_container(*bytes);
}

std::string num(double v, int digits) {
    if (std::isinf(v)) return "inf";
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}

int run_demo(const DemoArgs& args) {
    auto files = bench::expand_inputs({(fs::path(args.data) / "images").string()});
    if (!files) return report(files.error());
    std::error_code ec;
    fs::create_directories(args.out, ec);
    if (ec) return report(make_error(ErrorKind::write_failed, ec.message(), args.out));

    nlohmann::json rows = nlohmann::json::array();
    if (!args.json) {
        std::cout << std::left << std::setw(14) << "image" << std::setw(13) << "step"
                  << std::right << std::setw(10) << "bytes" << std::setw(8) << "bpp"
                  << std::setw(10) << "PSNR dB" << std::setw(9) << "SSIM" << std::setw(8)
                  << "maxerr" << std::setw(9) << "ms" << "\n";
    }
    Progress progress("demo", files->size() * std::size(kSteps));
    for (const std::string& file : *files) {
        auto original = load_image(file);
        if (!original) return report(original.error());
        const std::string stem = fs::path(file).stem().string();
        for (const Step& step : kSteps) {
            progress.step(stem + " " + step.name);
            auto t0 = std::chrono::steady_clock::now();
            const bool itc = std::string_view(step.ext) == "itc";
            int ch = step.channels ? step.channels : original->channels();
            if (!itc) {
                // A format without alpha (PPM, JPEG) gets the image without it.
                auto caps = format_capabilities(step.ext);
                if (!caps) return report(caps.error());
                if (has_alpha(ch) && !caps->alpha) ch -= 1;
            }
            if (ch < 3 && std::string_view(step.ext) == "ppm") ch = 3;
            auto converted = convert(original->view(), itc ? original->type() : step.type, ch);
            if (!converted) return report(converted.error());
            const std::string path =
                (fs::path(args.out) / (stem + "." + step.name + "." + step.ext)).string();
            auto back = itc ? write_and_read_itc(path, converted->view())
                            : write_and_read(path, converted->view(), step.quality);
            if (!back) return report(back.error());
            const double ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count();
            // Compare in the original's type: the reference is the original converted to the
            // step's layout (so a grey step is judged against the original's luma).
            auto reference = convert(original->view(), original->type(), ch);
            auto restored = convert(back->view(), original->type(), ch);
            if (!reference) return report(reference.error());
            if (!restored) return report(restored.error());
            auto stats = error_stats(reference->view(), restored->view());
            if (!stats) return report(stats.error());
            auto s = ssim(reference->view(), restored->view());
            if (!s) return report(s.error());
            const auto bytes = fs::file_size(path, ec);
            const double bpp = 8.0 * double(bytes) / (double(original->width()) * original->height());
            nlohmann::json row{{"image", file},     {"step", step.name},
                               {"output", path},    {"file_bytes", bytes},
                               {"bits_per_pixel", bpp}, {"max_abs_error", stats->max_abs_error},
                               {"ssim", *s},        {"milliseconds", ms}};
            row["psnr_db"] = std::isinf(stats->psnr_db) ? nlohmann::json("inf")
                                                        : nlohmann::json(stats->psnr_db);
            rows.push_back(row);
            if (!args.json) {
                progress.done();
                std::cout << std::left << std::setw(14) << stem << std::setw(13) << step.name
                          << std::right << std::setw(10) << bytes << std::setw(8) << num(bpp, 2)
                          << std::setw(10) << num(stats->psnr_db, 2) << std::setw(9)
                          << num(*s, 4) << std::setw(8) << stats->max_abs_error << std::setw(9)
                          << num(ms, 1) << "\n";
            }
        }
    }
    progress.done();

    // Frame sequences: temporal difference coding of DATA/sequence in its three modes.
    nlohmann::json seq_rows = nlohmann::json::array();
    const fs::path seq_dir = fs::path(args.data) / "sequence";
    if (fs::is_directory(seq_dir)) {
        auto seq_files = bench::expand_inputs({seq_dir.string()});
        if (!seq_files) return report(seq_files.error());
        std::vector<Image> frames;
        for (const std::string& f : *seq_files) {
            auto img = load_image(f);
            if (!img) return report(img.error());
            frames.push_back(std::move(*img));
        }
        if (!args.json) std::cout << "\nsequence " << seq_dir.string() << ", " << frames.size()
                                  << " frames, keyframe every 16, step 8:\n";
        for (codec::TemporalMode mode : {codec::TemporalMode::lossless,
                                         codec::TemporalMode::open_loop,
                                         codec::TemporalMode::closed_loop}) {
            codec::SequenceOptions o;
            o.mode = mode;
            o.step = 8;
            o.keyframe_interval = 16;
            auto r = analyse_sequence(frames, o);
            if (!r) return report(r.error());
            const std::string path =
                (fs::path(args.out) / ("sequence." + std::string(codec::to_string(mode)) + ".itc"))
                    .string();
            if (Status st = write_file_atomic(path, r->bytes); !st) return report(st.error());
            nlohmann::json j = to_json(*r);
            j["output"] = path;
            seq_rows.push_back(j);
            if (!args.json) {
                std::cout << "  " << std::left << std::setw(12) << codec::to_string(mode)
                          << std::right << std::setw(9) << r->bytes.size() << " bytes "
                          << num(r->bits_per_pixel, 3) << " bpp, max error per frame:";
                for (const FrameReport& f : r->frames) std::cout << " " << f.max_abs_error;
                std::cout << "\n";
            }
        }
    }
    auto extras = run_demo_extras(*files, args.data, args.out, !args.json);
    if (!extras) return report(extras.error());
    if (args.json) print_json({{"images", rows}, {"sequences", seq_rows}, {"extras", *extras}});
    return kExitOk;
}

// ---------------------------------------------------------------- the rasterizer demos

std::string demo_names() {
    std::string names;
    for (const demos::Demo& d : demos::raster_demos()) names += (names.empty() ? "" : ", ") + std::string(d.name);
    return names;
}

int list_demos(bool json) {
    if (json) {
        nlohmann::json list = nlohmann::json::array();
        for (const demos::Demo& d : demos::raster_demos())
            list.push_back({{"name", d.name}, {"explanation", d.explanation}});
        print_json({{"demos", list}});
        return kExitOk;
    }
    std::size_t width = 0;
    for (const demos::Demo& d : demos::raster_demos()) width = std::max(width, std::string_view(d.name).size());
    for (const demos::Demo& d : demos::raster_demos())
        std::cout << std::left << std::setw(int(width) + 2) << d.name << d.explanation << "\n";
    return kExitOk;
}

// Runs the named demos, each into OUT/NAME; prints the files written (or JSON).
int run_raster_demos(const DemoArgs& args) {
    std::vector<const demos::Demo*> chosen;
    if (args.name == "all") {
        for (const demos::Demo& d : demos::raster_demos()) chosen.push_back(&d);
    } else if (const demos::Demo* d = demos::find_demo(args.name)) {
        chosen.push_back(d);
    } else {
        std::cerr << "imgtool: demo: unknown demo '" << args.name << "'; the demos are: " << demo_names()
                  << " (or all; no name runs the main demo pipeline). Run with --list or --help for more "
                     "information.\n";
        return kExitUsage;
    }
    demos::DemoEnv env;
    env.data_dir = args.data;
    nlohmann::json results = nlohmann::json::array();
    for (const demos::Demo* d : chosen) {
        demos::DemoOutput out((fs::path(args.out) / d->name).string());
        const auto t0 = std::chrono::steady_clock::now();
        Status st = d->run(env, out);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!st) {
            Error e = st.error();
            e.message = "demo " + std::string(d->name) + ": " + e.message;
            return report(e);
        }
        nlohmann::json files = nlohmann::json::array();
        for (const demos::WrittenFile& f : out.files()) {
            nlohmann::json j{{"path", f.path}, {"bytes", f.bytes}, {"what", f.what}};
            if (f.width > 0) {
                j["width"] = f.width;
                j["height"] = f.height;
            }
            files.push_back(j);
        }
        results.push_back({{"name", d->name}, {"explanation", d->explanation}, {"seconds", s}, {"files", files}});
        if (!args.json) {
            std::cout << d->name << " (" << num(s, 2) << " s): " << d->explanation << "\n";
            for (const demos::WrittenFile& f : out.files()) {
                std::cout << "  wrote " << f.path << " (";
                if (f.width > 0) std::cout << f.width << "x" << f.height << ", ";
                std::cout << f.bytes << " bytes): " << f.what << "\n";
            }
        }
    }
    if (args.json) print_json({{"demos", results}});
    return kExitOk;
}

}  // namespace

Subcommand demo_command() {
    return {"demo", "Run the demo pipeline on shipped data, or one of the rasterizer's annotated demos",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<DemoArgs>();
                sub.add_option("name", args->name,
                               "A rasterizer demo (" + demo_names() +
                                   ") or all; without it the main demo pipeline runs");
                sub.add_flag("--list", args->list, "List the rasterizer demos, one line each (with --json: as JSON)");
                sub.add_option("--data", args->data, "Folder holding images/ (and scenes/ for the demos)")
                    ->capture_default_str();
                sub.add_option("--out", args->out,
                               "Folder for the outputs; a named demo writes into OUT/NAME")
                    ->capture_default_str();
                sub.add_flag("--json", args->json, "Print the table (or the files written) as JSON");
                set_examples(sub, {"imgtool demo", "imgtool demo --data data --out /tmp/demo --json",
                                   "imgtool demo --list", "imgtool demo shading    (writes out/demo/shading/shading.png)",
                                   "imgtool demo all --out /tmp/demos"});
                return [args] {
                    if (args->list) return list_demos(args->json);
                    if (!args->name.empty()) return run_raster_demos(*args);
                    return run_demo(*args);
                };
            }};
}

}  // namespace imgtool::cli
