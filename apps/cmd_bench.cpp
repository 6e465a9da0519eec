// imgtool bench AREA ...: run-time benchmarks, one sub-subcommand per area, all printing through
// the shared harness (table, --json lines, --csv file). Areas: io, codec, seq, color, quantize,
// render, raster, sim.
#include <malloc.h>

#include <memory>

#include "apps/bench/bench_codec.hpp"
#include "apps/bench/bench_color.hpp"
#include "apps/bench/bench_io.hpp"
#include "apps/bench/bench_render.hpp"
#include "apps/bench/bench_jpeg.hpp"
#include "apps/bench/bench_quantize.hpp"
#include "apps/bench/bench_raster.hpp"
#include "apps/bench/bench_seq.hpp"
#include "apps/bench/bench_sim.hpp"
#include "apps/bench/bench_startup.hpp"
#include "apps/cli.hpp"

namespace imgtool::cli {

namespace {

struct OutputArgs {
    bool json = false;
    std::string csv;
    int runs = 5;
};

void add_output_options(CLI::App& sub, OutputArgs& out) {
    sub.add_flag("--json", out.json, "Print one JSON object per result (JSON Lines)");
    sub.add_option("--csv", out.csv, "Also write the results as CSV to this file");
    sub.add_option("--runs", out.runs, "Timed runs per measurement (median reported; min 5)")
        ->check(CLI::Range(5, 1000))
        ->capture_default_str();
}

// Steady allocation behaviour for timing: glibc adapts its mmap and trim thresholds while a
// program runs, so the same operation could page-fault its buffers in one case and not in the
// next (measured: a 2x swing of decode MP/s). Large fixed thresholds keep freed memory in the
// heap for every case alike.
void steady_malloc() {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

int emit(const bench::Report& report, const OutputArgs& out) {
    if (out.json) {
        report.print_json_lines();
    } else {
        report.print_table();
    }
    if (!out.csv.empty()) {
        if (auto st = report.write_csv(out.csv); !st) return cli::report(st.error());
    }
    return kExitOk;
}

}  // namespace

Subcommand bench_command() {
    return {"bench", kBenchSummary,
            [](CLI::App& sub) -> std::function<int()> {
                sub.require_subcommand(1);
                CLI::App* io = sub.add_subcommand(
                    "io", "Read/write megapixels per second per file format (PNG by libpng, PNM by "
                          "imgtool, the rest through the OpenImageIO module), "
                          "libpng as reference for PNG");
                auto io_args = std::make_shared<bench::IoBenchOptions>();
                auto io_out = std::make_shared<OutputArgs>();
                io->add_option("DIR_OR_FILES", io_args->inputs, "Images, or folders of images")
                    ->required();
                io->add_option("--formats", io_args->formats, "Formats to measure")
                    ->delimiter(',')
                    ->capture_default_str();
                add_output_options(*io, *io_out);
                set_examples(*io, {"imgtool bench io data/images",
                                   "imgtool bench io data/images/kodim01.png --formats png,exr "
                                   "--json",
                                   "imgtool bench io data/images --csv io.csv"});
                CLI::App* codec = sub.add_subcommand(
                    "codec", "Codec chains: bits per pixel and encode/decode MP/s, with libpng "
                             "(levels 6, 9), QOI and zlib in the same run; --lossy: JPEG against "
                             "libjpeg-turbo (bpp, PSNR, SSIM, MP/s, BD-rate, RD plot)");
                auto codec_args = std::make_shared<bench::CodecBenchOptions>();
                auto lossy_args = std::make_shared<bench::LossyBenchOptions>();
                auto codec_out = std::make_shared<OutputArgs>();
                auto lossless = std::make_shared<bool>(false);
                auto lossy = std::make_shared<bool>(false);
                auto* lossless_flag = codec->add_flag("--lossless", *lossless, "Lossless chains (the default)");
                codec->add_flag("--lossy", *lossy, "The JPEG codec against libjpeg-turbo")
                    ->excludes(lossless_flag);
                codec->add_option("DIR_OR_FILES", codec_args->inputs, "Images, or folders of images")
                    ->required();
                codec->add_option("--chains", codec_args->chains, "Lossless: chains to measure")
                    ->delimiter(',')
                    ->capture_default_str();
                codec->add_option("--qualities", lossy_args->qualities, "Lossy: JPEG qualities")
                    ->delimiter(',')
                    ->check(CLI::Range(1, 100))
                    ->capture_default_str();
                codec->add_option("--subsampling", lossy_args->subsamplings,
                                  "Lossy: chroma subsamplings (the first one is plotted)")
                    ->delimiter(',')
                    ->check(CLI::IsMember({"444", "422", "420"}))
                    ->capture_default_str();
                codec->add_option("--plot", lossy_args->plot,
                                  "Lossy: write the rate-distortion plot (bpp vs PSNR) as SVG");
                add_output_options(*codec, *codec_out);
                set_examples(*codec, {"imgtool bench codec --lossless data/images",
                                      "imgtool bench codec --lossless data/images --chains "
                                      "lossless,diff+huffman --json",
                                      "imgtool bench codec --lossy data/images --plot rd.svg",
                                      "imgtool bench codec --lossy data/images/kodim01.png "
                                      "--qualities 75 --subsampling 420 --csv jpeg.csv"});
                CLI::App* seq = sub.add_subcommand(
                    "seq", "Frame sequences: lossless, open- and closed-loop lossy; bits per "
                           "pixel, MP/s and the per-frame error (drift)");
                auto seq_args = std::make_shared<bench::SeqBenchOptions>();
                auto seq_out = std::make_shared<OutputArgs>();
                seq->add_option("DIR_OR_FILES", seq_args->inputs, "Frames in order, or a folder")
                    ->required();
                seq->add_option("--step", seq_args->step, "Quantizer step of the lossy modes")
                    ->check(CLI::Range(1, 255))
                    ->capture_default_str();
                seq->add_option("--keyframe-interval", seq_args->keyframe_interval,
                                "A keyframe every N frames")
                    ->check(CLI::Range(1, 65535))
                    ->capture_default_str();
                add_output_options(*seq, *seq_out);
                set_examples(*seq, {"imgtool bench seq data/sequence --step 8"});
                CLI::App* rnd = sub.add_subcommand(
                    "render", "Ray tracer: time and RMSE per AA mode and sample count; primary-ray "
                              "Mrays/s with Embree in the same run");
                auto rnd_args = std::make_shared<bench::RenderBenchOptions>();
                auto rnd_out = std::make_shared<OutputArgs>();
                rnd->add_option("--scene-dir", rnd_args->scene_dir, "Folder of the example scenes")
                    ->capture_default_str();
                rnd->add_option("--scenes", rnd_args->scenes, "Scenes (file names without .json)")
                    ->delimiter(',')
                    ->capture_default_str();
                rnd->add_option("--width", rnd_args->width, "Image width of the AA measurements")
                    ->check(CLI::Range(8, 4096))
                    ->capture_default_str();
                rnd->add_option("--height", rnd_args->height, "Image height of the AA measurements")
                    ->check(CLI::Range(8, 4096))
                    ->capture_default_str();
                rnd->add_option("--ref-spp", rnd_args->ref_spp, "Samples per pixel of the reference")
                    ->check(CLI::Range(1, 65536))
                    ->capture_default_str();
                rnd->add_option("--threads", rnd_args->threads, "Threads (ours and Embree alike)")
                    ->check(CLI::Range(1, 256))
                    ->capture_default_str();
                rnd->add_option("--mesh-triangles", rnd_args->mesh_triangles,
                                "Triangles of the generated mesh")
                    ->check(CLI::Range(100, 20000000))
                    ->capture_default_str();
                rnd->add_option("--ray-width", rnd_args->ray_width, "Image width of the primary-ray throughput")
                    ->check(CLI::Range(8, 8192))
                    ->capture_default_str();
                rnd->add_option("--ray-height", rnd_args->ray_height, "Image height of the primary-ray throughput")
                    ->check(CLI::Range(8, 8192))
                    ->capture_default_str();
                rnd->add_flag("--skip-aa", rnd_args->skip_aa, "Only the primary-ray throughput");
                rnd->add_flag("--skip-rays", rnd_args->skip_rays, "Only the AA measurements");
                add_output_options(*rnd, *rnd_out);
                set_examples(*rnd, {"imgtool bench render",
                                    "imgtool bench render --scenes whitted --width 320 --height 240",
                                    "imgtool bench render --skip-aa --mesh-triangles 500000 --json"});
                CLI::App* ras = sub.add_subcommand(
                    "raster", "Rasterizer: frame time, triangles/s and fragments/s on the bunny "
                              "and a 2M-triangle mesh (Gouraud, one light, depth test, culling), "
                              "with Mesa's llvmpipe (OSMesa) on the same frames and threads");
                auto ras_args = std::make_shared<bench::RasterBenchOptions>();
                auto ras_out = std::make_shared<OutputArgs>();
                ras->add_option("--bunny", ras_args->bunny, "OBJ mesh of the first measurement")
                    ->capture_default_str();
                ras->add_option("--width", ras_args->width, "Frame width")
                    ->check(CLI::Range(8, 8192))
                    ->capture_default_str();
                ras->add_option("--height", ras_args->height, "Frame height")
                    ->check(CLI::Range(8, 8192))
                    ->capture_default_str();
                ras->add_option("--threads", ras_args->threads,
                                "Threads of imgtool and llvmpipe alike (0 = all cores)")
                    ->check(CLI::Range(0, 256))
                    ->capture_default_str();
                ras->add_option("--mesh-triangles", ras_args->mesh_triangles,
                                "Triangles of the generated mesh")
                    ->check(CLI::Range(100, 20000000))
                    ->capture_default_str();
                ras->add_flag("--skip-bunny", ras_args->skip_bunny, "No bunny");
                ras->add_flag("--skip-mesh", ras_args->skip_mesh, "No generated mesh");
                ras->add_flag("--skip-fill", ras_args->skip_fill, "No fill-rate rows (textured, blended full-screen quads)");
                ras->add_option("--save", ras_args->save_dir,
                                "Folder to write both renders of each mesh to (PNG)");
                add_output_options(*ras, *ras_out);
                set_examples(*ras, {"imgtool bench raster", "imgtool bench raster --threads 1 --json",
                                    "imgtool bench raster --skip-mesh --save out"});
                CLI::App* simb = sub.add_subcommand(
                    "sim", "Scene simulation: explicit Euler, symplectic Euler and RK4 per step dt "
                           "— ns per step, position error of a projectile and of a mass on a spring "
                           "against their closed forms, energy drift of the spring over 10^4 steps");
                auto sim_args = std::make_shared<bench::SimBenchOptions>();
                auto sim_out = std::make_shared<OutputArgs>();
                simb->add_option("--integrators", sim_args->integrators, "Integrators to measure")
                    ->delimiter(',')
                    ->check(CLI::IsMember({"euler", "symplectic", "rk4"}))
                    ->capture_default_str();
                simb->add_option("--steps", sim_args->steps, "Steps dt in seconds")
                    ->delimiter(',')
                    ->check(CLI::Range(1e-6, 1.0))
                    ->capture_default_str();
                simb->add_option("--energy-steps", sim_args->energy_steps,
                                 "Steps of the energy-drift (and timing) run")
                    ->check(CLI::Range(1, 10000000))
                    ->capture_default_str();
                add_output_options(*simb, *sim_out);
                set_examples(*simb, {"imgtool bench sim", "imgtool bench sim --integrators rk4 --steps 0.01,0.005 --json",
                                     "imgtool bench sim --csv sim.csv"});
                CLI::App* color = sub.add_subcommand(
                    "color", "Colour conversions of 8-bit sRGB images (linear, XYZ, Lab): MP/s "
                             "and max error, with OpenColorIO and lcms2 in the same run");
                auto color_args = std::make_shared<bench::ColorBenchOptions>();
                auto color_out = std::make_shared<OutputArgs>();
                color->add_option("DIR_OR_FILES", color_args->inputs, "Images, or folders of images")
                    ->required();
                color->add_option("--ocio-config", color_args->ocio_config,
                                  "OpenColorIO config (default: $OCIO, else the shipped one)");
                add_output_options(*color, *color_out);
                set_examples(*color, {"imgtool bench color data/images",
                                      "imgtool bench color data/images/kodim01.png --json",
                                      "imgtool bench color data/images --runs 11 --csv color.csv"});
                CLI::App* quant = sub.add_subcommand(
                    "quantize", "Colour quantization: PSNR, mean ΔE00 and time per method, colour "
                                "count and dithering, with libimagequant (speeds 1, 4, 10) in the "
                                "same run");
                auto quant_args = std::make_shared<bench::QuantizeBenchOptions>();
                auto quant_out = std::make_shared<OutputArgs>();
                quant->add_option("DIR_OR_FILES", quant_args->inputs, "Images, or folders of images")
                    ->required();
                quant->add_option("--colors", quant_args->colors, "Palette sizes (2-256)")
                    ->delimiter(',')
                    ->check(CLI::Range(2, 256))
                    ->capture_default_str();
                quant->add_option("--methods", quant_args->methods, "Methods to measure")
                    ->delimiter(',')
                    ->check(CLI::IsMember({"kmeans", "median-cut", "octree", "popularity"}))
                    ->capture_default_str();
                quant->add_option("--dithers", quant_args->dithers, "Dither modes to measure")
                    ->delimiter(',')
                    ->check(CLI::IsMember({"none", "fs", "bayer4", "bayer8"}))
                    ->capture_default_str();
                quant->add_option("--liq-speeds", quant_args->liq_speeds,
                                  "libimagequant speeds (1-10)")
                    ->delimiter(',')
                    ->check(CLI::Range(1, 10))
                    ->capture_default_str();
                quant->add_option("--threads", quant_args->threads,
                                  "imgtool threads (0 = all cores)")
                    ->check(CLI::Range(0, 256))
                    ->capture_default_str();
                add_output_options(*quant, *quant_out);
                set_examples(*quant, {"imgtool bench quantize data/images",
                                      "imgtool bench quantize data/images --colors 256,64,16 "
                                      "--json",
                                      "imgtool bench quantize data/images/kodim01.png --methods "
                                      "kmeans --dithers none --csv q.csv"});
                CLI::App* startup = sub.add_subcommand(
                    "startup", "Whole-process time of one-shot commands (--version, decode "
                               "JPEG to PPM, convert PNG to PPM) against djpeg, ImageMagick and "
                               "oiiotool in the same run");
                auto startup_args = std::make_shared<bench::StartupBenchOptions>();
                auto startup_out = std::make_shared<OutputArgs>();
                startup->add_option("--image", startup_args->image,
                                    "8-bit RGB photograph the commands work on")
                    ->capture_default_str();
                startup_out->runs = 11;
                add_output_options(*startup, *startup_out);
                set_examples(*startup, {"imgtool bench startup", "imgtool bench startup --json"});
                set_examples(sub, {"imgtool bench io data/images --json",
                                   "imgtool bench codec --lossless data/images",
                                   "imgtool bench codec --lossy data/images",
                                   "imgtool bench seq data/sequence",
                                   "imgtool bench color data/images",
                                   "imgtool bench quantize data/images",
                                   "imgtool bench render", "imgtool bench raster",
                                   "imgtool bench sim", "imgtool bench startup"});
                return [io, io_args, io_out, codec, codec_args, codec_out, lossy, lossy_args, seq,
                        seq_args, seq_out, rnd, rnd_args, rnd_out, ras, ras_args, ras_out, simb,
                        sim_args, sim_out, color,
                        color_args, color_out, quant, quant_args, quant_out, startup, startup_args,
                        startup_out] {
                    steady_malloc();
                    if (startup->parsed()) {
                        startup_args->runs = startup_out->runs;
                        auto report = bench::run_startup_bench(*startup_args);
                        if (!report) return cli::report(report.error());
                        return emit(*report, *startup_out);
                    }
                    if (rnd->parsed()) {
                        rnd_args->timing.runs = rnd_out->runs;
                        auto report = bench::run_render_bench(*rnd_args);
                        if (!report) return cli::report(report.error());
                        return emit(*report, *rnd_out);
                    }
                    if (ras->parsed()) {
                        ras_args->timing.runs = ras_out->runs;
                        auto report = bench::run_raster_bench(*ras_args);
                        if (!report) return cli::report(report.error());
                        return emit(*report, *ras_out);
                    }
                    if (simb->parsed()) {
                        sim_args->timing.runs = sim_out->runs;
                        auto report = bench::run_sim_bench(*sim_args);
                        if (!report) return cli::report(report.error());
                        return emit(*report, *sim_out);
                    }
                    if (color->parsed()) {
                        color_args->timing.runs = color_out->runs;
                        auto report = bench::run_color_bench(*color_args);
                        if (!report) return cli::report(report.error());
                        return emit(*report, *color_out);
                    }
                    if (quant->parsed()) {
                        quant_args->timing.runs = quant_out->runs;
                        auto report = bench::run_quantize_bench(*quant_args);
                        if (!report) return cli::report(report.error());
                        return emit(*report, *quant_out);
                    }
                    if (seq->parsed()) {
                        seq_args->timing.runs = seq_out->runs;
                        auto report = bench::run_seq_bench(*seq_args);
                        if (!report) return cli::report(report.error());
                        return emit(*report, *seq_out);
                    }
                    if (io->parsed()) {
                        io_args->timing.runs = io_out->runs;
                        auto report = bench::run_io_bench(*io_args);
                        if (!report) return cli::report(report.error());
                        return emit(*report, *io_out);
                    }
                    if (codec->parsed() && *lossy) {
                        lossy_args->inputs = codec_args->inputs;
                        lossy_args->timing.runs = codec_out->runs;
                        auto report = bench::run_lossy_codec_bench(*lossy_args);
                        if (!report) return cli::report(report.error());
                        return emit(*report, *codec_out);
                    }
                    if (codec->parsed()) {
                        codec_args->timing.runs = codec_out->runs;
                        auto report = bench::run_lossless_codec_bench(*codec_args);
                        if (!report) return cli::report(report.error());
                        return emit(*report, *codec_out);
                    }
                    return kExitUsage;
                };
            }};
}

}  // namespace imgtool::cli

// The module's entry point (apps/main.cpp loads it for `imgtool bench`).
extern "C" __attribute__((visibility("default"))) imgtool::cli::Subcommand (*imgtool_bench_command_v1())() {
    return &imgtool::cli::bench_command;
}
