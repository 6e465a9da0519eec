// imgtool encode IN OUT --codec CHAIN and imgtool decode IN OUT: lossless coding of an image
// into the .itc container (codec/lossless/FORMAT.md) and back, bit-exact; `--codec jpeg` writes a JFIF
// file with the project's own JPEG encoder, and decode reads JPEG files with its own decoder.
// `encode IN... --out-dir DIR [--shard I/N]` codes several inputs (the batch form, apps/cli.hpp).
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>

#include "apps/cli.hpp"
#include "apps/image_formats.hpp"
#include "apps/jpeg_options.hpp"
#include "codec/lossless/container.hpp"
#include "color/core/file_io.hpp"
#include "color/core/image_io.hpp"

namespace imgtool::cli {

namespace {

struct EncodeArgs {
    std::string input, output, codec;  // not given: by the output's extension
    bool codec_given = false;
    std::string format;
    bool json = false;
    JpegCliOptions jpeg;
    BatchArgs batch;  // IN OUT, or IN... --out-dir DIR
};

struct DecodeArgs {
    std::string input, output, format, decoder = "own";
    JpegCliOptions jpeg;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The encode summary of one input as JSON (printed as is with --json).
nlohmann::json encode_summary(const EncodeArgs& args, const Image& img, std::size_t file_bytes,
                              const std::string& chain, double seconds) {
    const double pixels = double(img.width()) * img.height();
    const double raw = double(img.size_bytes());
    return {{"input", args.input},
            {"output", args.output},
            {"codec", args.codec},
            {"chain", chain},
            {"width", img.width()},
            {"height", img.height()},
            {"channels", img.channels()},
            {"sample_type", std::string(to_string(img.type()))},
            {"raw_bytes", raw},
            {"file_bytes", file_bytes},
            {"bits_per_pixel", 8.0 * double(file_bytes) / pixels},
            {"ratio", raw / double(file_bytes)},
            {"encode_seconds", seconds}};
}

// The one-line text form of the summary (nothing when the file went to stdout).
void print_encode_line(const nlohmann::json& j) {
    const std::string output = j["output"];
    if (output == "-") return;
    std::cout << output << ": " << j["chain"].get<std::string>() << ", " << j["file_bytes"].get<std::size_t>()
              << " bytes, " << std::fixed << std::setprecision(3) << j["bits_per_pixel"].get<double>()
              << " bits/pixel, ratio " << std::setprecision(2) << j["ratio"].get<double>() << ":1, "
              << std::setprecision(1) << j["encode_seconds"].get<double>() * 1e3 << " ms\n";
}

Result<nlohmann::json> encode_jpeg(const EncodeArgs& args, const Image& src) {
    auto img = jpeg_input(src.view(), args.input);
    if (!img) return img.error();
    auto opts = args.jpeg.encode_options();
    if (!opts) return opts.error();
    const codec::JpegEncodeOptions& o = *opts;
    auto t0 = std::chrono::steady_clock::now();
    auto bytes = codec::encode_jpeg(img->view(), o);
    if (!bytes) return Error{bytes.error().kind, bytes.error().message, args.input, {}};
    const double seconds = seconds_since(t0);
    if (Status st = write_file_atomic(args.output, *bytes); !st) return st.error();
    std::string desc = "jpeg q" + std::to_string(o.quality) +
                       (img->channels() == 1 ? " gray" : " " + args.jpeg.subsampling) +
                       (o.progressive ? " progressive" : "") +
                       (o.progressive && o.optimize_scans.value_or(o.rdo) ? " scans-optimized" : "") +
                       (o.optimize ? " optimized" : "") +
                       (o.rdo ? " rdo" : "") + (o.base_tables ? " user tables" : "") +
                       (o.restart_interval ? " restart " + std::to_string(o.restart_interval) : "");
    return encode_summary(args, *img, bytes->size(), desc, seconds);
}

// The codec of `encode`: --codec, else the output's format (.jpg → jpeg, .itc or '-' → the
// lossless chain); a contradiction between both, or an output that is neither, is an error.
Result<std::string> encode_codec(const EncodeArgs& args) {
    WriteRequest w;
    w.format = args.format;
    w.codec = args.codec;
    if (args.codec_given) {
        if (args.codec.empty()) {
            return make_error(ErrorKind::invalid_argument,
                              "--codec is empty: name a chain (e.g. diff+huffman), lossless or jpeg");
        }
        if (auto st = check_codec_matches(args.output, w); !st) return st.error();
        return args.codec;
    }
    auto format = output_format(args.output, w);
    if (!format) return format.error();
    if (*format == kJpeg) return std::string("jpeg");
    if (*format == kItc || (args.output == "-" && args.format.empty())) return std::string("lossless");
    return make_error(ErrorKind::invalid_argument,
                      "encode writes the .itc container or JPEG (.jpg), not ." + *format +
                          "; use `imgtool convert` for other formats",
                      args.output);
}

// One input to one output; args.codec is already resolved.
Result<nlohmann::json> encode_one(const EncodeArgs& args) {
    auto img = load_image(args.input);
    if (!img) return img.error();
    if (args.codec == "jpeg") return encode_jpeg(args, *img);
    auto t0 = std::chrono::steady_clock::now();
    auto enc = codec::encode_named(img->view(), args.codec);
    if (!enc) return Error{enc.error().kind, enc.error().message, args.input, {}};
    const double seconds = seconds_since(t0);
    const codec::ImageShape shape{img->width(), img->height(), img->channels(), img->type()};
    const auto file = codec::write_container(shape, img->color_space(), *enc);
    if (Status st = write_file_atomic(args.output, file); !st) return st.error();
    return encode_summary(args, *img, file.size(), enc->chain.to_string(), seconds);
}

int run_encode(EncodeArgs args, bool jpeg_options_given) {
    // Batch outputs are named .jpg for JPEG (--codec jpeg, --format jpeg), else .itc.
    const bool jpeg_named = args.codec == "jpeg" || args.format == "jpeg" || args.format == "jpg";
    BatchPlan plan;
    if (int rc = plan_batch("encode", args.batch, jpeg_named ? "jpg" : "itc", plan); rc != kExitOk) return rc;
    // The codec follows from the options and the output's extension, the same for every job.
    args.output = plan.jobs.empty() ? "x." + (args.batch.ext.empty() ? std::string("itc") : args.batch.ext)
                                    : plan.jobs.front().output;
    auto codec = encode_codec(args);
    if (!codec) return report(codec.error());
    args.codec = *codec;
    if (args.codec != "jpeg" && jpeg_options_given) {
        std::cerr << "imgtool: --quality, --subsampling, --optimize, --progressive, --rdo, --tune, "
                     "--restart, --qtables and --quant-table need --codec jpeg (or a .jpg output)\n";
        return kExitUsage;
    }
    if (plan.batch && args.codec != "jpeg" && !codec::is_lossless_preset(args.codec)) {  // before any input
        if (auto chain = codec::parse_chain(args.codec); !chain) return report(chain.error());
    }
    return run_batch(
        "encode", plan, args.json,
        [&](const BatchJob& job) {
            EncodeArgs one = args;
            one.input = job.input;
            one.output = job.output;
            return encode_one(one);
        },
        print_encode_line);
}

int run_decode(const DecodeArgs& args) {
    ReadRequest r;
    r.decoder = args.decoder;
    r.jpeg = args.jpeg.decode_options();
    auto img = load_image(args.input, r);
    if (!img) return report(img.error());
    WriteRequest w;
    w.format = args.format;
    if (Status st = save_image(args.output, img->view(), w); !st) return report(st.error());
    return kExitOk;
}

}  // namespace

Subcommand encode_command() {
    return {"encode", "Code an image losslessly into the imgtool container (.itc), or as JPEG",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<EncodeArgs>();
                add_batch_options(sub, args->batch,
                                  "IN OUT: the input image (" + read_formats_help() +
                                      ") and the output, .itc container or .jpg ('-' for stdout: the "
                                      "container unless --codec jpeg or --format jpeg); with --out-dir: "
                                      "the inputs IN...",
                                  "the outputs' extension (default: jpg for --codec jpeg or --format "
                                  "jpeg, else itc; it chooses the codec like OUT's would)");
                CLI::Option* codec_opt = sub.add_option("--codec", args->codec,
                               "Chain of stages joined with '+' (rle, rle-packbits, diff, ctx, "
                               "huffman, huffman4, deflate), a preset: 'lossless' (fast: the best "
                               "diff chain), 'lossless-ctx' (context modelling with rANS, smaller), "
                               "'lossless-ctx-golomb' (JPEG-LS-like Golomb-Rice codes) (an .itc "
                               "output), or 'jpeg' (the project's own baseline JPEG encoder, a "
                               "JFIF file); default: by OUT's extension (.itc: lossless)");
                sub.add_option("--format", args->format, "Output format for '-': itc or jpeg")
                    ->check(CLI::IsMember({"itc", "jpeg", "jpg"}));
                add_jpeg_encode_options(sub, args->jpeg);
                sub.add_flag("--json", args->json,
                             "Print one JSON object (with --out-dir: an array, one object per input)");
                set_examples(sub, {"imgtool encode kodim01.png k1.itc",
                                   "imgtool encode kodim01.png k1.itc --codec diff+rle+huffman",
                                   "imgtool encode kodim01.png k1.itc --codec lossless-ctx",
                                   "imgtool encode frame.png f.itc --codec rle-packbits --json",
                                   "imgtool encode kodim01.png k1.jpg --codec jpeg --quality 85",
                                   "imgtool encode kodim01.png k1.jpg --codec jpeg --subsampling "
                                   "444 --optimize --restart 8",
                                   "imgtool encode kodim01.png k1.jpg --codec jpeg --rdo",
                                   "imgtool encode kodim01.png k1.jpg --codec jpeg --progressive",
                                   "imgtool encode data/images --out-dir out/itc --json",
                                   "imgtool encode a.png b.png c.png --out-dir out/jpg --codec jpeg "
                                   "--quality 85 --shard 0/2"});
                CLI::App* app = &sub;
                return [args, app, codec_opt] {
                    args->codec_given = codec_opt->count() > 0;
                    return run_encode(*args, jpeg_encode_options_given(*app));
                };
            }};
}

Subcommand decode_command() {
    return {"decode", "Decode an imgtool container (bit-exactly) or a JPEG file to an image file",
            [](CLI::App& sub) -> std::function<int()> {
                auto args = std::make_shared<DecodeArgs>();
                sub.add_option("IN", args->input,
                               "Container, sequence (frame 0), JPEG or any image: " +
                                   read_formats_help())
                    ->required();
                sub.add_option("OUT", args->output,
                               "Output image, format from the extension or --format: " +
                                   write_formats_help())
                    ->required();
                sub.add_option("--format", args->format, "Output format (needed for '-' unless PNM)");
                sub.add_option("--decoder", args->decoder,
                               "JPEG input: imgtool's own decoder or OpenImageIO's libjpeg")
                    ->check(CLI::IsMember({"own", "oiio"}))
                    ->capture_default_str();
                add_jpeg_decode_options(sub, args->jpeg);
                set_examples(sub, {"imgtool decode k1.itc k1.png",
                                   "imgtool decode photo.jpg photo.png",
                                   "imgtool decode photo.jpg photo.png --upsampling box"});
                return [args] { return run_decode(*args); };
            }};
}

}  // namespace imgtool::cli
