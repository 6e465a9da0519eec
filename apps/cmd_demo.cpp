// imgtool demo: the main job's pipeline on shipped data. For now: read each image in
// DATA/images, convert it through several formats, sample types and layouts, read it back,
// compare with the original and print a table. Later issues add coding and rendering steps.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/bench/inputs.hpp"
#include "apps/cli.hpp"
#include "color/image_convert.hpp"
#include "color/image_io.hpp"
#include "color/metrics.hpp"

namespace imgtool::cli {

namespace {

namespace fs = std::filesystem;

struct DemoArgs {
    std::string data = "data";
    std::string out = "out/demo";
    bool json = false;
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
};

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
        std::cout << std::left << std::setw(14) << "image" << std::setw(11) << "step"
                  << std::right << std::setw(10) << "bytes" << std::setw(8) << "bpp"
                  << std::setw(10) << "PSNR dB" << std::setw(9) << "SSIM" << std::setw(8)
                  << "maxerr" << std::setw(9) << "ms" << "\n";
    }
    Progress progress("demo", files->size() * std::size(kSteps));
    for (const std::string& file : *files) {
        auto original = read_image(file);
        if (!original) return report(original.error());
        const std::string stem = fs::path(file).stem().string();
        for (const Step& step : kSteps) {
            progress.step(stem + " " + step.name);
            auto t0 = std::chrono::steady_clock::now();
            // A format without alpha (PPM, JPEG) gets the image without it.
            auto caps = format_capabilities(step.ext);
            if (!caps) return report(caps.error());
            int ch = step.channels ? step.channels : original->channels();
            if (has_alpha(ch) && !caps->alpha) ch -= 1;
            if (ch < 3 && std::string_view(step.ext) == "ppm") ch = 3;
            auto converted = convert(original->view(), step.type, ch);
            if (!converted) return report(converted.error());
            const std::string path =
                (fs::path(args.out) / (stem + "." + step.name + "." + step.ext)).string();
            WriteOptions wopt;
            wopt.quality = step.quality;
            if (auto st = write_image(path, converted->view(), wopt); !st) return report(st.error());
            auto back = read_image(path);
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
                std::cout << std::left << std::setw(14) << stem << std::setw(11) << step.name
                          << std::right << std::setw(10) << bytes << std::setw(8) << num(bpp, 2)
                          << std::setw(10) << num(stats->psnr_db, 2) << std::setw(9)
                          << num(*s, 4) << std::setw(8) << stats->max_abs_error << std::setw(9)
                          << num(ms, 1) << "\n";
            }
        }
    }
    progress.done();
    if (args.json) print_json(rows);
    return kExitOk;
}

}  // namespace

Subcommand demo_command() {
    return {"demo", "Run the demo pipeline on shipped data and print a table",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<DemoArgs>();
                sub.add_option("--data", args->data, "Folder holding images/")
                    ->capture_default_str();
                sub.add_option("--out", args->out, "Folder for the outputs")
                    ->capture_default_str();
                sub.add_flag("--json", args->json, "Print the table as JSON");
                set_examples(sub, {"imgtool demo", "imgtool demo --data data --out /tmp/demo --json"});
                return [args] { return run_demo(*args); };
            }};
}

}  // namespace imgtool::cli
