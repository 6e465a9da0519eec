// imgtool demo: the main job on shipped data, written as one self-contained HTML report
// (OUT/index.html, apps/demo_report/): the Whitted scene rendered by both renderers and a shipped
// photograph, each through the pipeline of `imgtool pipeline` (every codec: size, error, time,
// error maps, RD and time-against-error plots); a short rendered animation under the sequence
// codec's three modes; every image of DATA/images written in several formats, sample types and
// layouts, read back and compared, coded into the .itc container, by imgtool's JPEG and its
// quantizer; DATA/sequence by temporal differences; the gamut diagram. Prints the report's path
// and a short summary table (--json: everything as one object).
//
// `imgtool demo NAME` runs one of the rasterizer's annotated demos instead
// (apps/raster_demos/raster_demos.hpp), `imgtool demo all` every one, `imgtool demo --list` names
// them. A named demo writes into OUT/NAME (OUT is --out, default out/demo, the same root as the
// main pipeline's outputs) and prints every file it wrote.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string_view>
#include <tuple>

#include "apps/bench/inputs.hpp"
#include "apps/cli.hpp"
#include "apps/image_formats.hpp"
#include "apps/demo_extras.hpp"
#include "apps/demo_report/demo_report.hpp"
#include "apps/pipeline/pipeline_report.hpp"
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

// Prints a report table aligned as the pipeline's tables are (pipeline::format_columns); an
// empty last column keeps the figures right-aligned, its separator trimmed.
void print_table(const demo_page::Table& t) {
    std::vector<std::string> head = t.header;
    head.push_back("");
    std::vector<std::vector<std::string>> rows = t.rows;
    for (auto& row : rows) row.push_back("");
    std::istringstream lines(pipeline::format_columns(head, rows));
    for (std::string line; std::getline(lines, line);) {
        while (!line.empty() && line.back() == ' ') line.pop_back();
        std::cout << line << "\n";
    }
}

nlohmann::json record_json(const pipeline::CodecRecord& r) {
    if (!r.ok())
        return {{"codec", r.codec}, {"status", "error"}, {"stage", r.failed_stage}, {"error", r.error->describe()}};
    return {{"codec", r.codec},
            {"status", "ok"},
            {"bytes", r.coded.size()},
            {"bits_per_pixel", r.bits_per_pixel},
            {"psnr_db", std::isinf(r.psnr_db) ? nlohmann::json("inf") : nlohmann::json(r.psnr_db)},
            {"ssim", r.ssim},
            {"delta_e00_mean", r.delta_e_mean},
            {"delta_e00_max", r.delta_e_max},
            {"exact", r.exact},
            {"encode_ms", r.encode_s * 1e3},
            {"decode_ms", r.decode_s * 1e3}};
}

// The report's runs: the Whitted scene by both renderers and the first photograph through the
// pipeline, the animation under the sequence codec. A scene that is not shipped is left out.
Status run_report_pipelines(const DemoArgs& args, const std::vector<std::string>& photos,
                            demo_page::ReportInputs& in) {
    auto codecs = pipeline::parse_codec_list(std::string(pipeline::kDefaultCodecs) + ",png");
    if (!codecs) return codecs.error();
    const fs::path scenes = fs::path(args.data) / "scenes";
    const fs::path whitted = scenes / "whitted.json";
    std::vector<std::tuple<std::string, std::string, pipeline::InputOptions>> jobs;
    if (fs::exists(whitted)) {
        jobs.push_back({"whitted-ray", "Whitted scene, ray tracer", {whitted.string(), "ray", 400, 300, 0}});
        jobs.push_back({"whitted-raster", "Whitted scene, rasterizer", {whitted.string(), "raster", 400, 300, 0}});
    }
    if (!photos.empty())
        jobs.push_back({"photo", "Photograph " + fs::path(photos.front()).filename().string(),
                        {photos.front(), "ray", 0, 0, 0}});
    // The animation: bounce.json (spheres under gravity, integrated by the scene's simulation
    // block, seen by a still camera: what temporal difference coding is for).
    const fs::path anim = scenes / "bounce.json";
    Progress progress("demo report", jobs.size() + (fs::exists(anim) ? 1 : 0));
    for (auto& [id, title, io] : jobs) {
        progress.step(title);
        auto run = demo_page::run_pipeline_in_memory(id, title, io, *codecs);
        if (!run) return run.error();
        in.pipelines.push_back(std::move(*run));
    }
    if (fs::exists(anim)) {
        progress.step("animation");
        auto a = demo_page::run_animation(anim.string(), 0, 15, 240, 180, 8, 16);
        if (!a) return a.error();
        in.animation = std::move(*a);
    }
    progress.done();
    return Status::success();
}

int run_demo(const DemoArgs& args) {
    const auto start = std::chrono::steady_clock::now();
    auto files = bench::expand_inputs({(fs::path(args.data) / "images").string()});
    if (!files) return report(files.error());
    std::error_code ec;
    fs::create_directories(args.out, ec);
    if (ec) return report(make_error(ErrorKind::write_failed, ec.message(), args.out));

    nlohmann::json rows = nlohmann::json::array();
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
        }
    }
    auto extras = run_demo_extras(*files, args.data, args.out, false);
    if (!extras) return report(extras.error());

    demo_page::ReportInputs in;
    in.formats = rows;
    in.sequences = seq_rows;
    in.extras = *extras;
    in.data_dir = args.data;
    in.command = "imgtool demo --data " + args.data + " --out " + args.out;
    if (Status st = run_report_pipelines(args, *files, in); !st) return report(st.error());
    in.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    auto html = demo_page::report_html(in);
    if (!html) return report(html.error());
    const std::string page = (fs::path(args.out) / "index.html").string();
    if (Status st = write_file_atomic(page, std::span(reinterpret_cast<const std::uint8_t*>(html->data()), html->size()));
        !st)
        return report(st.error());

    if (args.json) {
        nlohmann::json pipelines = nlohmann::json::array();
        for (const demo_page::PipelineRun& run : in.pipelines) {
            nlohmann::json r = nlohmann::json::array();
            for (const pipeline::CodecRecord& rec : run.rows) r.push_back(record_json(rec));
            pipelines.push_back({{"id", run.id},
                                 {"title", run.title},
                                 {"width", run.input.reference.width()},
                                 {"height", run.input.reference.height()},
                                 {"render_ms", run.input.render_s * 1e3},
                                 {"rows", r}});
        }
        nlohmann::json out{{"images", rows},       {"sequences", seq_rows}, {"extras", *extras},
                           {"pipelines", pipelines}, {"report", page},       {"seconds", in.seconds}};
        if (in.animation) {
            nlohmann::json modes = nlohmann::json::array();
            for (const SequenceReport& m : in.animation->modes) modes.push_back(to_json(m));
            out["animation"] = {{"scene", in.animation->scene},
                                {"frames", in.animation->frames.size()},
                                {"intra_lossless_bytes", in.animation->intra_lossless_bytes},
                                {"modes", modes}};
        }
        print_json(out);
        return kExitOk;
    }
    print_table(demo_page::summary_table(in));
    std::cout << "\n" << rows.size() << " file round trips, " << seq_rows.size() << " sequence codings, "
              << in.pipelines.size() << " pipelines in " << num(in.seconds, 1) << " s\n"
              << "report: " << page << "\n";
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
