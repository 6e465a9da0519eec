// `imgtool bench all` (see bench_all.hpp): the area plan (what each area runs on the shipped
// data, full and --quick), running it, and writing the CSVs, summary.md and the plots.
#include "apps/bench/bench_all.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/bench/bench_codec.hpp"
#include "apps/bench/bench_color.hpp"
#include "apps/bench/bench_io.hpp"
#include "apps/bench/bench_jpeg.hpp"
#include "apps/bench/bench_plots.hpp"
#include "apps/bench/bench_quantize.hpp"
#include "apps/bench/bench_raster.hpp"
#include "apps/bench/bench_render.hpp"
#include "apps/bench/bench_seq.hpp"
#include "apps/bench/bench_sim.hpp"
#include "apps/bench/bench_startup.hpp"
#include "apps/bench/bench_summary.hpp"
#include "apps/bench/inputs.hpp"
#include "apps/cli.hpp"
#include "color/core/file_io.hpp"

namespace imgtool::bench {

namespace fs = std::filesystem;

// ---- Shards -----------------------------------------------------------------------------------

void add_shard_option(CLI::App& sub, std::string& shard_text, const std::string& help) {
    sub.add_option("--shard", shard_text, help)
        ->check(CLI::Validator(
            [](std::string& value) -> std::string {
                auto s = parse_shard(value);
                return s ? std::string() : s.error().message;
            },
            "I/N", "shard"));
}

std::vector<std::string> shard_of(const std::vector<std::string>& files, const Shard& shard) {
    std::vector<std::string> mine;
    for (std::size_t k = 0; k < files.size(); ++k)
        if (shard.selects(k)) mine.push_back(files[k]);
    return mine;
}

Status apply_shard(std::vector<std::string>& inputs, const std::string& shard_text) {
    if (shard_text.empty()) return {};
    auto shard = parse_shard(shard_text);
    if (!shard) return shard.error();
    auto files = expand_inputs(inputs);
    if (!files) return files.error();
    inputs = shard_of(*files, *shard);
    if (inputs.empty()) {
        cli::warn("bench: shard " + shard_text + " holds none of the " + std::to_string(files->size()) +
                  " inputs");
    }
    return {};
}

// ---- The area plan ----------------------------------------------------------------------------

namespace {

struct Plan {
    const AllOptions& options;
    std::vector<std::string> images;  // DATA/images: the shard's (--quick: its first one)
    // DATA/synthetic (renders, graphics), likewise; codec-lossless runs it beside the photographs.
    std::vector<std::string> synthetic;
    std::string data(const std::string& sub) const { return (fs::path(options.data_dir) / sub).string(); }
    // The area's default timing; --quick makes one warm-up run (the timed runs stay >= 5).
    TimingOptions timing(TimingOptions t) const {
        if (options.quick) t.warmup_runs = std::min(t.warmup_runs, 1);
        return t;
    }
};

struct AllArea {
    const char* name;
    bool image_inputs;  // runs the shard's DATA/images; the other areas run in shard 0 only
    // Runs the area; may leave a note (what it ran without) for summary.md.
    std::function<Result<Report>(const Plan&, std::string& note)> run;
    // Why the area cannot run here ("" = it can); optional.
    std::function<std::string(const Plan&)> skip = {};
};

// The start-up bench's reference programs that are not on $PATH, as "a, b" ("" = none).
std::string missing_startup_programs() {
    std::string missing;
    for (const std::string& tool : startup_reference_programs())
        if (!program_on_path(tool)) missing += (missing.empty() ? "" : ", ") + tool;
    return missing;
}

const std::vector<AllArea>& all_areas() {
    static const std::vector<AllArea> table = {
        {"io", true,
         [](const Plan& p, std::string&) {
             IoBenchOptions o;
             o.inputs = p.images;
             o.timing = p.timing(o.timing);
             return run_io_bench(o);
         }},
        {"color", true,
         [](const Plan& p, std::string&) {
             ColorBenchOptions o;
             o.inputs = p.images;
             std::error_code ec;
             if (fs::exists(p.data("ocio/config.ocio"), ec)) o.ocio_config = p.data("ocio/config.ocio");
             o.timing = p.timing(o.timing);
             return run_color_bench(o);
         }},
        {"codec-lossless", true,
         [](const Plan& p, std::string&) {
             CodecBenchOptions o;
             o.inputs = p.images;
             o.inputs.insert(o.inputs.end(), p.synthetic.begin(), p.synthetic.end());
             if (p.options.quick) o.references = {"png-6", "qoi", "jpeg-ls", "webp", "jxl-e3"};
             o.timing = p.timing(o.timing);
             return run_lossless_codec_bench(o);
         }},
        {"codec-lossy", true,
         [](const Plan& p, std::string&) {
             LossyBenchOptions o;
             o.inputs = p.images;
             if (p.options.quick) o.subsamplings = {"420"};  // 5 qualities: enough for BD-rate and rd.svg
             o.timing = p.timing(o.timing);
             return run_lossy_codec_bench(o);
         }},
        {"seq", false,
         [](const Plan& p, std::string&) {
             SeqBenchOptions o;
             o.inputs = {p.data("sequence")};
             o.timing = p.timing(o.timing);
             return run_seq_bench(o);
         }},
        {"quantize", true,
         [](const Plan& p, std::string&) {
             QuantizeBenchOptions o;
             o.inputs = p.images;
             if (p.options.quick) {
                 o.dithers = {"none"};
                 o.liq_speeds = {4};
             }
             o.timing = p.timing(o.timing);
             return run_quantize_bench(o);
         }},
        {"render", false,
         [](const Plan& p, std::string& note) {
             RenderBenchOptions o;
             o.scene_dir = p.data("scenes");
             if (p.options.quick) {
                 o.scenes = {"whitted", "bunny"};
                 o.width = 128, o.height = 96;
                 o.ray_width = 320, o.ray_height = 240;
                 o.mesh_triangles = 100000;
                 note = "quick: scenes whitted and bunny at 128x96, 320x240 primary rays, a 100k-triangle torus";
             }
             o.timing = p.timing(o.timing);
             return run_render_bench(o);
         }},
        {"raster", false,
         [](const Plan& p, std::string& note) {
             RasterBenchOptions o;
             o.bunny = p.data("meshes/bunny.obj");
             if (p.options.quick) {
                 o.skip_mesh = true;
                 note = "quick: without the 2M-triangle mesh";
             }
             o.timing = p.timing(o.timing);
             return run_raster_bench(o);
         }},
        {"sim", false,
         [](const Plan& p, std::string&) {
             SimBenchOptions o;
             o.timing = p.timing(o.timing);
             return run_sim_bench(o);
         }},
        {"startup", false,
         [](const Plan& p, std::string& note) -> Result<Report> {
             StartupBenchOptions o;
             o.image = p.data("images/kodim01.png");
             if (p.options.quick) o.runs = 5;
             if (auto missing = missing_startup_programs(); !missing.empty())
                 note = "without " + missing + " (not on PATH): those rows have no reference";
             return run_startup_bench(o);
         },
         // It compares process times with other programs: without any of them, nothing to compare.
         [](const Plan&) -> std::string {
             for (const std::string& tool : startup_reference_programs())
                 if (program_on_path(tool)) return "";
             return "skipped: none of the reference programs (" + missing_startup_programs() + ") is on PATH";
         }},
    };
    return table;
}

// The areas --areas selects, in run order; "codec" selects both codec areas.
std::vector<const AllArea*> selected(const std::vector<std::string>& names) {
    std::vector<const AllArea*> out;
    for (const AllArea& a : all_areas()) {
        bool want = names.empty();
        for (const std::string& n : names)
            want = want || n == a.name || (n == "codec" && std::string(a.name).rfind("codec-", 0) == 0);
        if (want) out.push_back(&a);
    }
    return out;
}

Status write_text(const fs::path& path, const std::string& text) {
    return write_file_atomic(path.string(),
                             std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<std::string> all_area_names() {
    std::vector<std::string> names;
    for (const AllArea& a : all_areas()) names.push_back(a.name);
    return names;
}

// ---- Running it ---------------------------------------------------------------------------------

int run_all(const AllOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    bool failed = false;
    const fs::path out = options.out_dir;
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) return cli::report(make_error(ErrorKind::write_failed, "cannot create the folder: " + ec.message(), out.string()));

    // DATA/images, sharded; --quick keeps the shard's first image.
    Plan plan{options, {}, {}};
    const std::string shard_text =
        options.shard.count > 1 ? std::to_string(options.shard.index) + "/" + std::to_string(options.shard.count) : "";
    std::optional<Error> images_error;
    if (auto files = expand_inputs({plan.data("images")})) {
        plan.images = shard_of(*files, options.shard);
    } else {
        images_error = files.error();
    }
    if (options.quick && plan.images.size() > 1) plan.images.resize(1);
    // DATA/synthetic is optional (a --data folder without it runs the photographs alone).
    if (std::error_code dir_ec; fs::is_directory(plan.data("synthetic"), dir_ec)) {
        if (auto files = expand_inputs({plan.data("synthetic")})) plan.synthetic = shard_of(*files, options.shard);
        if (options.quick && plan.synthetic.size() > 1) plan.synthetic.resize(1);
    }

    const auto areas = selected(options.areas);
    std::vector<AreaResult> results;
    nlohmann::json files = nlohmann::json::array();
    cli::Progress progress("bench all", areas.size());
    for (const AllArea* area : areas) {
        progress.step(area->name);
        AreaResult r;
        r.name = area->name;
        const auto started = std::chrono::steady_clock::now();
        if (area->image_inputs && images_error) {
            r.error = images_error;
        } else if (area->image_inputs && plan.images.empty()) {
            r.note = "skipped: shard " + shard_text + " holds no image of " + plan.data("images");
        } else if (!area->image_inputs && options.shard.index != 0) {
            r.note = "skipped: runs in shard 0 only";
        } else if (std::string why = area->skip ? area->skip(plan) : ""; !why.empty()) {
            r.note = why;
        } else {
            try {
                auto report = area->run(plan, r.note);
                if (report) {
                    r.report = std::move(*report);
                } else {
                    r.error = report.error();
                }
            } catch (const std::exception& e) {
                r.error = make_error(ErrorKind::invalid_argument, std::string("exception: ") + e.what());
            }
        }
        r.seconds = seconds_since(started);
        const fs::path csv = out / (r.name + ".csv");
        if (r.report) {
            if (Status st = r.report->write_csv(csv.string()); !st) {
                r.error = st.error();
            } else {
                files.push_back(csv.string());
            }
        }
        if (r.error) {
            failed = true;
            fs::remove(csv, ec);  // no stale figures of an earlier run beside this run's summary
            cli::report(make_error(r.error->kind, "bench all: area " + r.name + " failed: " + r.error->describe()));
        }
        results.push_back(std::move(r));
    }
    progress.done();

    const std::vector<SummaryRow> rows = summarize(results);
    for (const PlotFile& plot : summary_plots(results)) {
        if (Status st = write_text(out / plot.name, plot.svg); !st) {
            failed = true;
            cli::report(st.error());
        } else {
            files.push_back((out / plot.name).string());
        }
    }
    SummaryContext context{machine_info(), options.quick, shard_text, seconds_since(t0)};
    const fs::path summary = out / "summary.md";
    if (Status st = write_text(summary, summary_markdown(rows, results, context)); !st) {
        failed = true;
        cli::report(st.error());
    } else {
        files.insert(files.begin(), summary.string());
    }

    if (options.json) {
        nlohmann::json doc{{"areas", nlohmann::json::object()},
                           {"summary", nlohmann::json::array()},
                           {"files", files},
                           {"errors", nlohmann::json::object()},
                           {"notes", nlohmann::json::object()},
                           {"machine", {{"cores", context.machine.cores}, {"cpu", context.machine.cpu},
                                        {"date", context.machine.date}}},
                           {"quick", options.quick},
                           {"total_s", context.total_seconds}};
        if (!shard_text.empty()) doc["shard"] = shard_text;
        for (const AreaResult& r : results) {
            nlohmann::json records = nlohmann::json::array();
            if (r.report)
                for (const Record& rec : r.report->records()) records.push_back(rec.to_json());
            doc["areas"][r.name] = records;
            if (r.error) doc["errors"][r.name] = cli::to_json(*r.error);
            if (!r.note.empty()) doc["notes"][r.name] = r.note;
        }
        for (const SummaryRow& row : rows) doc["summary"].push_back(row.to_json());
        cli::print_json(doc);
    } else {
        std::cout << summary_table_markdown(rows) << "\n";
        for (const auto& f : files) std::cout << "wrote " << f.get<std::string>() << "\n";
    }
    return failed ? cli::kExitFailure : cli::kExitOk;
}

std::function<int()> setup_all_command(CLI::App& sub) {
    auto o = std::make_shared<AllOptions>();
    auto shard = std::make_shared<std::string>();
    std::string names;
    for (const std::string& n : all_area_names()) names += (names.empty() ? "" : ",") + n;
    sub.add_flag("--quick", o->quick, "Small runs of every area (one image, small sizes): a few minutes");
    sub.add_option("--out", o->out_dir, "Folder for AREA.csv, summary.md and the SVG plots")->capture_default_str();
    sub.add_option("--data", o->data_dir, "Folder of the shipped inputs (images, sequence, scenes, meshes, ocio)")
        ->capture_default_str();
    sub.add_option("--areas", o->areas, "Areas to run, of " + names + " (codec: both codec areas)")
        ->delimiter(',')
        ->check(CLI::Validator(
            [names](std::string& value) -> std::string {
                if (value == "codec") return {};
                for (const std::string& n : all_area_names())
                    if (value == n) return {};
                return "unknown area '" + value + "'; valid: " + names + ", codec";
            },
            "AREA", "area"));
    add_shard_option(sub, *shard,
                     "Run only image k of DATA/images (sorted) with k % N == I; the areas without image "
                     "inputs run in shard 0 only");
    sub.add_flag("--json", o->json, "Print one JSON object {areas, summary, files, ...} instead of the table");
    sub.footer(
        "\nWrites into --out, each file atomically: AREA.csv per area, summary.md (one row per capability:\n"
        "ours, the reference library's figure, the ratio; medians over the inputs; the machine, date,\n"
        "mode and run time) and rd.svg, aa.svg, quantize.svg, sim.svg, lossless.svg. Prints the summary\n"
        "table and the files written; progress on stderr. A failing area is reported, the others still\n"
        "run, and the exit status is 1. --quick: one image, one warm-up, smaller scenes, qualities,\n"
        "dithers and sizes, no 2M-triangle meshes (about a minute on 2 cores).\n"
        "\nExamples:\n  imgtool bench all --quick\n  imgtool bench all --out out/bench\n"
        "  imgtool bench all --quick --areas sim,seq --json\n  imgtool bench all --areas io,codec --shard 0/2\n");
    return [o, shard] {
        if (!shard->empty()) o->shard = *parse_shard(*shard);
        return run_all(*o);
    };
}

}  // namespace imgtool::bench
