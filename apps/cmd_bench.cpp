// imgtool bench AREA ...: run-time benchmarks, one sub-subcommand per area, all printing through
// the shared harness (table, --json lines, --csv file). Areas: io, codec, seq, quantize.
#include <malloc.h>

#include <memory>

#include "apps/bench/bench_codec.hpp"
#include "apps/bench/bench_io.hpp"
#include "apps/bench/bench_quantize.hpp"
#include "apps/bench/bench_seq.hpp"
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
    return {"bench", "Benchmarks: run time (median of >= 5 runs) against a reference library",
            [](CLI::App& sub) -> std::function<int()> {
                sub.require_subcommand(1);
                CLI::App* io = sub.add_subcommand(
                    "io", "Read/write megapixels per second per file format (OpenImageIO), "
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
                             "(levels 6, 9), QOI and zlib in the same run");
                auto codec_args = std::make_shared<bench::CodecBenchOptions>();
                auto codec_out = std::make_shared<OutputArgs>();
                auto lossless = std::make_shared<bool>(false);
                codec->add_flag("--lossless", *lossless, "Lossless chains (the default)");
                codec->add_option("DIR_OR_FILES", codec_args->inputs, "Images, or folders of images")
                    ->required();
                codec->add_option("--chains", codec_args->chains, "Chains to measure")
                    ->delimiter(',')
                    ->capture_default_str();
                add_output_options(*codec, *codec_out);
                set_examples(*codec, {"imgtool bench codec --lossless data/images",
                                      "imgtool bench codec --lossless data/images --chains "
                                      "lossless,diff+huffman --json"});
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
                set_examples(sub, {"imgtool bench io data/images --json",
                                   "imgtool bench codec --lossless data/images",
                                   "imgtool bench seq data/sequence",
                                   "imgtool bench quantize data/images"});
                return [io, io_args, io_out, codec, codec_args, codec_out, seq, seq_args,
                        seq_out, quant, quant_args, quant_out] {
                    steady_malloc();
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
